image: fig2-upper-left-room.pgm
resolution: 0.15
origin: [-3.8121209063123196, 4.271252259309008, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
