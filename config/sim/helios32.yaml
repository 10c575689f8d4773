# liotrack sensor preset: helios32 (docs/simulator.md lists the sources)
# Merged over a scenario preset; keys are the fields() names of LidarConfig.
lidar:
  model: "helios32"                         # sensor name
  beams: 32                                 # number of lasers
  elevations: [-16.0, -15.0, -14.0, -13.0, -12.0, -11.0, -10.0, -9.0, -8.0, -7.0, -6.0, -5.0, -4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]  # deg, elevation of each laser (empty: HDL-64E table)
  azimuth_steps: 1800                       # columns per revolution
  max_range: 150.0                          # m, range limit at reference reflectivity
  min_range: 0.2                            # m, closer returns are dropped
  range_noise: 0.02                         # m, 1-sigma range noise
  dropout: 0.01                             # probability of a lost return
  reference_reflectivity: 0.8               # reflectance seen up to max_range
  intensity_noise: 0.03                     # 1-sigma intensity noise
  water_return_probability: 0.003           # probability of a return from water
