image: fig2-lower-left-room.pgm
resolution: 0.15
origin: [-2.405922921273628, -1.964853645803819, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
