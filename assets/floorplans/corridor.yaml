# a 12 x 7 m corridor with rooms on both sides (tools/floorplans, seed 11); generated, do not edit.
walls: corridor.png   # 240 x 140 px = 12 x 7 m
scale: 0.05
floor: 0.0
ceiling: 2.5
