# a 32 x 52 m warehouse: rack rows, long aisles, a cross aisle (tools/floorplans buildings, seed 1301); generated, do not edit.
# 680 x 1080 cells of 0.05 m, a 1 m unknown margin around the building
image: warehouse.pgm
resolution: 0.05
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
floor: 0.0
ceiling: 2.5
