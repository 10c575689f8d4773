# KITTI's sensor set (Velodyne HDL-64E at 1.73 m on a car, OXTS RT3003 GPS/IMU at 10 Hz), for
# `liotrack run --config config/kitti_hdl64.yaml` on KITTI data that does not come through
# --kitti (a converted bag, a raw drive; --kitti picks the same values through
# --odometry-preset auto). Every other key keeps its default (`liotrack config run`).
odometry:
  deskew:
    enabled: false      # the KITTI sweeps are already motion-compensated (docs/kitti.md)
  imu:
    gyro_noise: 0.005   # rad/s/sqrt(Hz): 10 Hz rates miss the car's ~1 Hz pitching
    accel_noise: 1.0    # m/s^2/sqrt(Hz): the OXTS packet stamps jitter by +-5 ms
  registration:
    max_neighbors: 10       # planes from up to 10 map points within 1 m (docs/kitti.md)
    plane_thickness: 0.01   # m, weight s^2 / (s^2 + lambda_min) of each plane
  fine_registration_voxel: 0.75  # m, 3 more iterations on the sweep at 0.75 m
  fine_iterations: 3
input:
  kitti:
    timestamps: raw     # the raw drive's OXTS stamps when <root>/raw/... is present
