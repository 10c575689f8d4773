#include "liotrack/io/trajectory_io.hpp"

#include <cmath>
#include <string>

#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using io_detail::parse_double;
using io_detail::Where;

bool is_comment(std::string_view line) {
  const auto t = io_detail::trim(line);
  return t.empty() || t.front() == '#';
}

void check_increasing(double t, const std::vector<StampedPose>& poses, const std::string& path, std::size_t line) {
  if (!poses.empty() && !(t > poses.back().t)) {
    throw InputError(path, line, "field 't': " + io_detail::format_double(t) + " is not after the previous stamp " +
                                     io_detail::format_double(poses.back().t));
  }
}

}  // namespace

Trajectory read_tum(const std::filesystem::path& path) {
  static constexpr const char* kNames[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<StampedPose> poses;
  poses.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (is_comment(lines[li])) continue;
    const auto tok = io_detail::split_ws(lines[li]);
    if (tok.size() != 8) {
      throw InputError(p, li + 1, "expected 8 values (t x y z qx qy qz qw), found " + std::to_string(tok.size()));
    }
    const Where at{p, li + 1};
    double v[8];
    for (std::size_t i = 0; i < 8; ++i) v[i] = parse_double(tok[i], at, kNames[i]);
    const Quat q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      throw InputError(p, li + 1, "field 'qx qy qz qw': quaternion norm " + io_detail::format_double(q.norm()) +
                                      " is not 1 (columns in the order qx qy qz qw?)");
    }
    check_increasing(v[0], poses, p, li + 1);
    poses.push_back({v[0], SE3(SO3(q), Vec3(v[1], v[2], v[3]))});
  }
  return Trajectory(std::move(poses));
}

void write_tum(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::string out = "# t x y z qx qy qz qw\n";
  for (const StampedPose& s : trajectory) {
    const Vec3& t = s.T_world_body.translation();
    const Quat& q = s.T_world_body.so3().quaternion();
    const double v[8] = {s.t, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    io_detail::append_values(out, v, 8);
    out += '\n';
  }
  io_detail::write_file(path, out);
}

std::vector<SE3> read_kitti_poses(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<SE3> poses;
  poses.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (io_detail::trim(lines[li]).empty()) continue;
    const auto tok = io_detail::split_ws(lines[li]);
    if (tok.size() != 12) {
      throw InputError(p, li + 1, "expected 12 values (3x4 [R | t] row-major), found " + std::to_string(tok.size()));
    }
    const Where at{p, li + 1};
    Mat3 R;
    Vec3 t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        const std::string field = "T(" + std::to_string(r) + "," + std::to_string(c) + ")";
        const double v = parse_double(tok[static_cast<std::size_t>(4 * r + c)], at, field);
        if (c < 3) R(r, c) = v; else t(r) = v;
      }
    }
    const double err = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!(err < 1e-3) || R.determinant() < 0.0) {
      throw InputError(p, li + 1, "rotation block is not a rotation (|R^T R - I| = " + io_detail::format_double(err) +
                                      ", det = " + io_detail::format_double(R.determinant()) + ")");
    }
    poses.emplace_back(SO3::from_matrix(R), t);
  }
  return poses;
}

Trajectory read_kitti_trajectory(const std::filesystem::path& path, const std::vector<double>& times, double period) {
  const auto poses = read_kitti_poses(path);
  if (!times.empty() && times.size() != poses.size()) {
    throw InputError(path.string(), "has " + std::to_string(poses.size()) + " poses but " +
                                        std::to_string(times.size()) + " times were given");
  }
  if (times.empty() && !(period > 0.0)) throw std::invalid_argument("read_kitti_trajectory: period must be > 0");
  std::vector<StampedPose> stamped;
  stamped.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = times.empty() ? static_cast<double>(i) * period : times[i];
    if (!stamped.empty() && !(t > stamped.back().t)) {
      throw std::invalid_argument("read_kitti_trajectory: times not increasing at pose " + std::to_string(i));
    }
    stamped.push_back({t, poses[i]});
  }
  return Trajectory(std::move(stamped));
}

void write_kitti_poses(const std::filesystem::path& path, const std::vector<SE3>& poses) {
  std::string out;
  for (const SE3& T : poses) {
    const Mat3 R = T.rotation();
    const Vec3& t = T.translation();
    const double v[12] = {R(0, 0), R(0, 1), R(0, 2), t.x(), R(1, 0), R(1, 1),
                          R(1, 2), t.y(),   R(2, 0), R(2, 1), R(2, 2), t.z()};
    io_detail::append_values(out, v, 12);
    out += '\n';
  }
  io_detail::write_file(path, out);
}

void write_kitti_poses(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::vector<SE3> poses;
  poses.reserve(trajectory.size());
  for (const StampedPose& s : trajectory) poses.push_back(s.T_world_body);
  write_kitti_poses(path, poses);
}

std::vector<double> read_times(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<double> times;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (is_comment(lines[li])) continue;
    const auto tok = io_detail::split_ws(lines[li]);
    if (tok.size() != 1) throw InputError(p, li + 1, "expected 1 value (t), found " + std::to_string(tok.size()));
    const double t = parse_double(tok[0], Where{p, li + 1}, "t");
    if (!times.empty() && !(t > times.back())) {
      throw InputError(p, li + 1, "field 't': " + io_detail::format_double(t) + " is not after the previous time");
    }
    times.push_back(t);
  }
  return times;
}

void write_times(const std::filesystem::path& path, const std::vector<double>& times) {
  std::string out;
  for (double t : times) out += io_detail::format_double(t) + '\n';
  io_detail::write_file(path, out);
}

}  // namespace liotrack
