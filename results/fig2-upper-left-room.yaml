image: fig2-upper-left-room.pgm
resolution: 0.15
origin: [-4.38627839835446, 5.573970317235255, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
