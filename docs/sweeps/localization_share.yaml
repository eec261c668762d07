# The localization share study of docs/localization.md as a sweep (docs/sweeps.md):
# the default scenario (the default world and its tour) over six seeds and five shares.
#   ceilsim sweep --spec docs/sweeps/localization_share.yaml --out sweeps/share --jobs 2
#   ceilsim sweep collect sweeps/share
verb: run
seeds: [1, 2, 3, 4, 5, 6]
grid:
  localization.scan_information_share: [0.1, 0.2, 0.3, 0.5, 1.0]
