# An unmanned surface vessel with a VLP-16 2 m above the water, a camera and GNSS/INS telemetry
# (seed 001; the simulator's harbour), for `liotrack fuse --config config/vlp16_usv.yaml`. The
# values of FusionRunConfig::harbour() (docs/fusion.md); every other key keeps its default
# (`liotrack config fuse`).
fusion:
  poses: telemetry              # GNSS -> UTM -> NED, roll/pitch/yaw from the INS
  mount_from_calibration: true  # LiDAR mount from the data set's IMU calibration
  telemetry:
    attitude:
      mode: complementary       # gyro between attitude fixes
      tau: 2.0                  # s: gyro bias x tau against the filtered telemetry noise (docs/fusion.md)
  tracker:
    ground:
      sensor_height: 2.0        # m, LiDAR above the water at rest
      margin: 0.15              # m, returns up to this height above the water are dropped
    measurement:
      vertical_resolution: 2.0  # deg, the VLP-16's beam spacing
      border_px: 8              # px, boxes this close to the image border are cut
evaluation:
  classes: [Boat]
  max_range: 50                 # m
