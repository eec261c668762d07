# a 9 x 7.5 m grid of 3 x 3 small rooms (tools/floorplans, seed 33); generated, do not edit.
walls: rooms.png   # 180 x 150 px = 9 x 7.5 m
scale: 0.05
floor: 0.0
ceiling: 2.5
