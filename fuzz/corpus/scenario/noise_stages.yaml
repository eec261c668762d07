noise:
  preset: kinect
  axial: false
  dropout_probability: 0.5
localization: {mode: both, method: point2point}
map: {near_filter: drop}
