# liotrack simulator preset: intersection (docs/simulator.md)
# Intersection: the ego waits in a queue on a four-lane approach (16 m, no parking), boxed in by
# a truck ahead, a bus at its stop on the right, a truck and a van in the left-turn lane and a
# bus behind, which all start slowly (0.8-1.4 m/s^2) around it; cross traffic (many trucks and
# buses, 5-9 m/s) and pedestrians first, then a protected left turn, then the ego's lanes. Moving
# objects fill most of the sweep while it waits: LiDAR-only odometry drifts here, LIO does not.
# Keys are the fields() names of ScenarioConfig; `--set key=value` overrides any of them.
scene: intersection                         # urban|highway|intersection|harbour
duration: 60.0                              # s, length of the sequence
rate: 10.0                                  # Hz, LiDAR sweep rate
seed: 1                                     # random seed; the same seed gives identical output
traffic_density: 1.5                        # relative number of road users
ego_speed: 9.0                              # m/s, ego cruise speed
traffic_speed: 11.0                         # m/s, mean vehicle cruise speed
aggressive: false                           # fast turns and hard braking (IMU stress)
mount_height: 1.73                          # m, LiDAR height above ground/water
lidar_imu_translation: [-0.81, 0.32, -0.8]  # m, translation of T_lidar_imu
lidar_imu_rpy: [0.85, -0.12, -0.05]         # deg, rotation of T_lidar_imu (roll pitch yaw)
ego_stop_duration: 15.0                     # s, intersection: ego waiting time
gt_range: 80.0                              # m, range of the ground-truth objects
road_width_min: 7.0                         # m
road_width_max: 12.0                        # m
building_setback_min: 5.0                   # m, building to road edge
building_setback_max: 15.0                  # m
block_length_min: 70.0                      # m, intersection spacing
block_length_max: 130.0                     # m
wave_roll_amplitude: 3.0                    # deg, vessel roll
wave_roll_period: 5.0                       # s
wave_pitch_amplitude: 1.5                   # deg, vessel pitch
wave_pitch_period: 4.0                      # s
wave_heave_amplitude: 0.15                  # m, vessel heave
wave_heave_period: 6.0                      # s
wave_yaw_amplitude: 1.0                     # deg, vessel yaw oscillation
wave_yaw_period: 8.0                        # s
threads: 0                                  # rendering threads (0 = all cores)
lidar:                                      # spinning LiDAR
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
imu:                                      # IMU
  enabled: true                             # simulate the IMU
  rate: 100.0                               # Hz, sample rate
  acc_noise_density: 0.0017                 # m/s^2/sqrt(Hz), accelerometer white noise
  gyro_noise_density: 0.00024               # rad/s/sqrt(Hz), gyroscope white noise
  acc_bias_random_walk: 4e-04               # m/s^3/sqrt(Hz), accelerometer bias walk
  gyro_bias_random_walk: 2e-05              # rad/s^2/sqrt(Hz), gyroscope bias walk
  acc_bias_initial: 0.02                    # m/s^2, 1-sigma initial accelerometer bias
  gyro_bias_initial: 0.001                  # rad/s, 1-sigma initial gyroscope bias
  gravity: 9.81                             # m/s^2
  time_offset: 0.0                          # s, IMU time stamp minus true time
gnss:                                      # GNSS / telemetry
  enabled: true                             # simulate GNSS/telemetry
  rate: 10.0                                # Hz
  origin_latitude: 49.011                   # deg, WGS84 latitude of the world origin
  origin_longitude: 8.4235                  # deg, WGS84 longitude of the world origin
  origin_altitude: 112.0                    # m, altitude of the world origin
  horizontal_noise: 0.3                     # m, 1-sigma east/north noise
  vertical_noise: 0.5                       # m, 1-sigma altitude noise
  attitude_noise: 0.2                       # deg, 1-sigma roll/pitch noise
  yaw_noise: 0.5                            # deg, 1-sigma yaw noise
  velocity_noise: 0.05                      # m/s, 1-sigma velocity noise
  attitude_convention: enu                  # enu|ned
  attitude_lag: 0.0                         # s, low-pass time constant of the reported attitude
  yaw_tilt_coupling: 0.0                    # rad/rad, roll error leaking into yaw
camera:                                      # camera and 2D detector
  enabled: true                             # simulate the camera detector
  width: 1242                               # px
  height: 375                               # px
  fx: 721.5377                              # px, focal length x
  fy: 721.5377                              # px, focal length y
  cx: 609.5593                              # px, principal point x
  cy: 172.854                               # px, principal point y
  position: [0.27, 0.0, -0.08]              # m, optical centre in the LiDAR frame
  rpy: [0.0, 0.0, 0.0]                      # deg, camera rotation in the LiDAR frame
  pixel_noise: 2.0                          # px, 1-sigma noise of each box edge
  miss_probability: 0.05                    # miss rate of a near, fully visible object
  miss_distance: 60.0                       # m, distance at which the detection probability halves
  occlusion_exponent: 1.0                   # detection probability ~ visible^exponent
  min_height: 12.0                          # px, minimum box height
  false_positives: 0.3                      # mean false positives per image
detector:                                      # 3D detector stand-in
  enabled: true                             # simulate 3D detections
  max_range: 70.0                           # m, detection range
  position_noise: 0.15                      # m, 1-sigma x/y noise
  height_noise: 0.05                        # m, 1-sigma z noise
  size_noise: 0.05                          # relative 1-sigma size noise
  yaw_noise: 2.0                            # deg, 1-sigma yaw noise
  flip_probability: 0.05                    # probability of a 180-degree heading flip
  persistent_flip_fraction: 0.3             # fraction of parked cars with persistent flips
  persistent_flip_run: 20.0                 # frames, mean run of a persistent flip state
  miss_probability: 0.03                    # miss rate of a near, fully visible object
  miss_distance: 50.0                       # m, distance at which the detection probability halves
  occlusion_exponent: 1.5                   # detection probability ~ visible^exponent
  false_positives: 0.5                      # mean false positives per frame
  score_mean: 8.0                           # mean score of a visible true positive
  score_std: 1.5                            # score 1-sigma
  false_positive_score: 1.0                 # mean score of a false positive
