# a 44 x 22 m office floor: two corridors, rooms off them (tools/floorplans buildings, seed 1302); generated, do not edit.
# 1150 x 600 cells of 0.04 m, a 1 m unknown margin around the building
image: office.pgm
resolution: 0.04
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
floor: 0.0
ceiling: 2.5
