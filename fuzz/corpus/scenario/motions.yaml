world: default
seed: 7
camera: {width: 64, height: 48, hfov_deg: 70}
noise: none
odometry: none
robot: {start: [1.5, 2.8, 90], radius: 0.2}
trajectory:
  - {drive: 1.5}
  - {turn: -90}
  - {height: 2.3}
  - {pitch: -30}
  - {measure: true}
  - {kidnap: [3, 6, 180]}
  - {lost: true}
