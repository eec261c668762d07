# a 36 x 34 m open hall with sparse pillars (tools/floorplans buildings, seed 1304); generated, do not edit.
# 760 x 720 cells of 0.05 m, a 1 m unknown margin around the building
image: open_hall.pgm
resolution: 0.05
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
floor: 0.0
ceiling: 2.5
