# a 14 x 11 m furnished house (furniture: low voxel objects) (tools/floorplans buildings, seed 1305); generated, do not edit.
# 533 x 433 cells of 0.03 m, a 1 m unknown margin around the building
image: house.pgm
resolution: 0.03
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
floor: 0.0
ceiling: 2.5
objects:
  - slices: [house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm, house_furniture/18x44.pgm]   # sofa, 0.45 m
    voxel: 0.05
    position: [0.25, 0.72, 0.0]
  - slices: [house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm, house_furniture/12x20.pgm]   # coffee table, 0.4 m
    voxel: 0.05
    position: [2.2, 1.52, 0.0]
  - slices: [house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm, house_furniture/8x30.pgm]   # tv stand, 0.5 m
    voxel: 0.05
    position: [5.41, 4, 0.0]
  - slices: [house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm, house_furniture/70x12.pgm]   # counter, 0.9 m
    voxel: 0.05
    position: [0.25, 10.15, 0.0]
  - slices: [house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm, house_furniture/28x18.pgm]   # table, 0.75 m
    voxel: 0.05
    position: [1.92, 7.75, 0.0]
  - slices: [house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm]   # bed, 0.5 m
    voxel: 0.05
    position: [11.75, 0.8, 0.0]
  - slices: [house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm, house_furniture/15x32.pgm]   # bath tub, 0.55 m
    voxel: 0.05
    position: [9.29, 4.97, 0.0]
  - slices: [house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm, house_furniture/40x28.pgm]   # bed, 0.5 m
    voxel: 0.05
    position: [11.75, 4.73, 0.0]
  - slices: [house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm, house_furniture/40x32.pgm]   # bed, 0.5 m
    voxel: 0.05
    position: [11.75, 9.1, 0.0]
  - slices: [house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm, house_furniture/24x10.pgm]   # desk, 0.75 m
    voxel: 0.05
    position: [7.88, 10.25, 0.0]
