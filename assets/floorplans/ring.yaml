# a 10 x 8 m loop corridor around a central block with side rooms (tools/floorplans, seed 44); generated, do not edit.
walls: ring.png   # 200 x 160 px = 10 x 8 m
scale: 0.05
floor: 0.0
ceiling: 2.5
