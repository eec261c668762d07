# a 10 x 8 m open hall with pillars (tools/floorplans, seed 22); generated, do not edit.
walls: hall.png   # 200 x 160 px = 10 x 8 m
scale: 0.05
floor: 0.0
ceiling: 2.5
