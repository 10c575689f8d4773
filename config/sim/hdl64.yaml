# liotrack sensor preset: hdl64 (docs/simulator.md lists the sources)
# Merged over a scenario preset; keys are the fields() names of LidarConfig.
lidar:
  model: "hdl64"                            # sensor name
  beams: 64                                 # number of lasers
  elevations: [-24.33, -23.83, -23.33, -22.83, -22.33, -21.83, -21.33, -20.83, -20.33, -19.83, -19.33, -18.83, -18.33, -17.83, -17.33, -16.83, -16.33, -15.83, -15.33, -14.83, -14.33, -13.83, -13.33, -12.83, -12.33, -11.83, -11.33, -10.83, -10.33, -9.83, -9.33, -8.83, -8.33, -7.9968, -7.6635, -7.3303, -6.9971, -6.6639, -6.3306, -5.9974, -5.6642, -5.331, -4.9977, -4.6645, -4.3313, -3.9981, -3.6648, -3.3316, -2.9984, -2.6652, -2.3319, -1.9987, -1.6655, -1.3323, -0.999, -0.6658, -0.3326, 6e-04, 0.3339, 0.6671, 1.0003, 1.3335, 1.6668, 2.0]  # deg, elevation of each laser (empty: HDL-64E table)
  azimuth_steps: 2083                       # columns per revolution
  max_range: 120.0                          # m, range limit at reference reflectivity
  min_range: 0.9                            # m, closer returns are dropped
  range_noise: 0.02                         # m, 1-sigma range noise
  dropout: 0.01                             # probability of a lost return
  reference_reflectivity: 0.8               # reflectance seen up to max_range
  intensity_noise: 0.03                     # 1-sigma intensity noise
  water_return_probability: 0.003           # probability of a return from water
