#pragma once
// Fixtures shared by the fusion tests: the KITTI sequence 0000 camera (P2 and
// R0_rect * Tr_velo_to_cam, values from training/calib/0000.txt) so that tests run without the
// data set.

#include "liotrack/io/calibration.hpp"

namespace liotrack::testing {

inline Camera kitti_camera() {
  Camera cam;
  cam.P << 721.5377, 0.0, 609.5593, 44.85728,  //
      0.0, 721.5377, 172.854, 0.2163791,        //
      0.0, 0.0, 1.0, 0.002745884;
  Mat4 R0 = Mat4::Identity();
  R0.topLeftCorner<3, 3>() << 0.9999239, 0.00983776, -0.007445048,  //
      -0.009869795, 0.9999421, -0.004278459,                        //
      0.007402527, 0.004351614, 0.9999631;
  Mat4 Tr = Mat4::Identity();
  Tr.topRows<3>() << 0.007533745, -0.9999714, -0.000616602, -0.004069766,  //
      0.01480249, 0.0007280733, -0.9998902, -0.07631618,                     //
      0.9998621, 0.00752379, 0.01480755, -0.2717806;
  cam.T_cam_lidar = SE3::from_matrix(R0 * Tr);
  cam.width = 1242;
  cam.height = 375;
  return cam;
}

}  // namespace liotrack::testing
