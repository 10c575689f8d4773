// `liotrack calib lidar-camera`: the LiDAR-to-camera extrinsic from 2D-3D correspondences
// (fusion/extrinsic_calibration.hpp: DLT, then Ceres), printed as a KITTI Tr_velo_to_cam line
// and as x y z roll pitch yaw, with the reprojection residual of every point and the RMS.
//
// Correspondences CSV: one "x,y,z,u,v" a line (m in the LiDAR frame, px); an optional header
// line "x,y,z,u,v", blank lines and '#' comments are skipped; anything else is an error naming
// file, line and field.
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "liotrack/core/errors.hpp"
#include "liotrack/fusion/extrinsic_calibration.hpp"
#include "liotrack/io/kitti_calib.hpp"

namespace liotrack::cli {

namespace {

struct Correspondences {
  std::vector<Vec3> points;
  std::vector<Vec2> pixels;
};

Correspondences read_correspondences(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the file");
  static constexpr const char* kFields[5] = {"x", "y", "z", "u", "v"};
  Correspondences out;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (n == 1 && line.substr(first).rfind("x,", 0) == 0) continue;  // header
    std::vector<std::string> tok;
    std::stringstream s(line);
    for (std::string t; std::getline(s, t, ',');) tok.push_back(t);
    if (tok.size() != 5) {
      throw InputError(path, n, "expected 5 comma-separated fields x,y,z,u,v, found " + std::to_string(tok.size()));
    }
    double v[5];
    for (std::size_t k = 0; k < 5; ++k) {
      std::string t = tok[k];
      const auto a = t.find_first_not_of(" \t");
      const auto b = t.find_last_not_of(" \t");
      t = a == std::string::npos ? "" : t.substr(a, b - a + 1);
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v[k]);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v[k])) {
        throw InputError(path, n, std::string("field '") + kFields[k] + "': not a finite number '" + t + "'");
      }
    }
    out.points.emplace_back(v[0], v[1], v[2]);
    out.pixels.emplace_back(v[3], v[4]);
  }
  if (out.points.size() < 6) {
    throw InputError(path, "needs at least 6 correspondences, found " + std::to_string(out.points.size()));
  }
  return out;
}

std::string row_major(const Mat34& T) {
  std::string s;
  char buf[32];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof(buf), "%s%.9e", s.empty() ? "" : " ", T(r, c));
      s += buf;
    }
  }
  return s;
}

}  // namespace

void register_calib(CLI::App& app) {
  struct Opts {
    CommonOptions common;
    std::string correspondences;
    std::vector<double> intrinsics;
    std::string calib;
  };
  auto o = std::make_shared<Opts>();
  auto* calib = app.add_subcommand("calib", "sensor calibration");
  calib->require_subcommand(1);
  auto* cmd = calib->add_subcommand("lidar-camera", "LiDAR-to-camera extrinsic from 2D-3D correspondences (seed 001, III-D)");
  cmd->add_option("--correspondences", o->correspondences, "CSV: x,y,z,u,v per line (m, LiDAR frame; px)")->required();
  auto* intr = cmd->add_option("--intrinsics", o->intrinsics, "fx fy cx cy (px) of an undistorted camera")->expected(4);
  auto* kc = cmd->add_option("--calib", o->calib,
                             "KITTI calib file: P2 and R0_rect are the camera (the output Tr_velo_to_cam "
                             "excludes R0_rect)");
  intr->excludes(kc);
  add_common_options(*cmd, o->common);
  add_config_help<ExtrinsicCalibrationConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    if (o->intrinsics.empty() == o->calib.empty()) {
      throw CLI::ValidationError("calib lidar-camera", "give exactly one of --intrinsics or --calib");
    }
    ExtrinsicCalibrationConfig cfg;
    if (!resolve_config(cfg, o->common)) return;
    cfg.validate();
    Mat34 P = Mat34::Zero();
    Mat3 R0 = Mat3::Identity();  // rectified camera <- camera
    if (!o->calib.empty()) {
      const KittiCalib k = read_kitti_calib(o->calib);
      P = k.P2;
      R0 = k.R0_rect;
    } else {
      const auto& i = o->intrinsics;
      if (!(i[0] > 0.0 && i[1] > 0.0)) throw CLI::ValidationError("--intrinsics", "fx and fy must be > 0");
      P << i[0], 0.0, i[2], 0.0, 0.0, i[1], i[3], 0.0, 0.0, 0.0, 1.0, 0.0;
    }
    const Correspondences c = read_correspondences(o->correspondences);
    const ExtrinsicCalibrationResult r = [&] {
      try {
        return calibrate_extrinsic(c.points, c.pixels, P, cfg);
      } catch (const std::invalid_argument& e) {
        throw InputError(o->correspondences, e.what());
      }
    }();
    // The estimate maps LiDAR points into the frame of P (the rectified camera for KITTI).
    const SE3 T_cam_lidar = SE3(SO3::from_matrix(R0.transpose()), Vec3::Zero()) * r.T_cam_lidar;
    const Vec3 rpy = T_cam_lidar.so3().rpy() * 180.0 / std::numbers::pi;
    const Vec3 t = T_cam_lidar.translation();
    std::printf("Tr_velo_to_cam: %s\n", row_major(se3_to_3x4(T_cam_lidar)).c_str());
    std::printf("T_cam_lidar x y z [m] roll pitch yaw [deg]: %.6f %.6f %.6f %.6f %.6f %.6f\n", t.x(), t.y(), t.z(),
                rpy.x(), rpy.y(), rpy.z());
    const SE3 T_lidar_cam = T_cam_lidar.inverse();
    const Vec3 rpy2 = T_lidar_cam.so3().rpy() * 180.0 / std::numbers::pi;
    std::printf("T_lidar_cam (camera in the LiDAR frame) x y z [m] roll pitch yaw [deg]: %.6f %.6f %.6f %.6f %.6f %.6f\n",
                T_lidar_cam.translation().x(), T_lidar_cam.translation().y(), T_lidar_cam.translation().z(), rpy2.x(),
                rpy2.y(), rpy2.z());
    std::printf("residuals [px] (projected - measured):\n  point      du      dv    norm\n");
    for (std::size_t i = 0; i < r.residuals.size(); ++i) {
      std::printf("  %5zu %7.3f %7.3f %7.3f\n", i + 1, r.residuals[i].x(), r.residuals[i].y(), r.residuals[i].norm());
    }
    std::printf("RMS %.4f px, max %.4f px over %zu points (DLT %.4f px; %d iterations, %s)\n", r.rms_px, r.max_px,
                r.residuals.size(), r.initial_rms_px, r.iterations, r.converged ? "converged" : "not converged");
  });
}

}  // namespace liotrack::cli
