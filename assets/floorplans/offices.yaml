# an 11 x 8 m office floor split recursively (tools/floorplans, seed 55); generated, do not edit.
walls: offices.png   # 220 x 160 px = 11 x 8 m
scale: 0.05
floor: 0.0
ceiling: 2.5
