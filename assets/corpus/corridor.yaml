# a 72 x 12 m building along one 2 m corridor (tools/floorplans buildings, seed 1303); generated, do not edit.
# 1480 x 280 cells of 0.05 m, a 1 m unknown margin around the building
image: corridor.pgm
resolution: 0.05
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
floor: 0.0
ceiling: 2.5
