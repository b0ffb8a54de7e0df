image: fig2-lower-left-room.pgm
resolution: 0.15
origin: [-1.2828501966720962, -3.250702068194802, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
