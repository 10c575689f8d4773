#include "liotrack/io/kitti_calib.hpp"

#include <array>
#include <cstdio>
#include <utility>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using io_detail::Where;

// One calibration entry: accepted spellings, expected number of values, destination.
struct Key {
  std::array<std::string_view, 2> names;
  std::size_t count;
};

template <class M>
void assign_row_major(M& m, const std::vector<double>& v) {
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) m(r, c) = v[static_cast<std::size_t>(r * m.cols() + c)];
  }
}

template <class M>
void append_row_major(std::string& out, std::string_view key, const M& m) {
  out += key;
  out += ':';
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) {
      out += ' ';
      out += io_detail::format_double(m(r, c));
    }
  }
  out += '\n';
}

}  // namespace

SE3 se3_from_3x4(const Mat34& T) {
  return {SO3::from_matrix(T.leftCols<3>()), T.col(3)};
}

Mat34 se3_to_3x4(const SE3& T) {
  Mat34 m;
  m.leftCols<3>() = T.rotation();
  m.col(3) = T.translation();
  return m;
}

SE3 KittiCalib::T_rect_lidar() const {
  Mat34 T;
  T.leftCols<3>() = R0_rect * Tr_velo_to_cam.leftCols<3>();
  T.col(3) = R0_rect * Tr_velo_to_cam.col(3);
  return se3_from_3x4(T);
}

SE3 KittiCalib::T_lidar_imu() const { return se3_from_3x4(Tr_imu_to_velo); }

KittiCalib read_kitti_calib(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  KittiCalib calib;
  std::array<std::vector<double>, 7> values;
  const std::array<Key, 7> keys{{
      {{"P0", "P0"}, 12},
      {{"P1", "P1"}, 12},
      {{"P2", "P2"}, 12},
      {{"P3", "P3"}, 12},
      {{"R0_rect", "R_rect"}, 9},
      {{"Tr_velo_to_cam", "Tr_velo_cam"}, 12},
      {{"Tr_imu_to_velo", "Tr_imu_velo"}, 12},
  }};
  std::array<std::size_t, 7> found_line{};
  std::array<std::string, 7> found_name;  // the file's spelling
  const auto lines = io_detail::split_lines(text);
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::string_view line = io_detail::trim(lines[li]);
    if (line.empty()) continue;
    const std::size_t colon = line.find(':');
    const std::size_t ws = line.find_first_of(" \t");
    std::string_view name;
    std::string_view rest;
    if (colon != std::string_view::npos && (ws == std::string_view::npos || colon < ws)) {
      name = line.substr(0, colon);
      rest = line.substr(colon + 1);
    } else {
      // Some tools write "KEY v1 v2 ..." without the colon.
      name = line.substr(0, ws);
      rest = ws == std::string_view::npos ? std::string_view() : line.substr(ws);
    }
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (name != keys[k].names[0] && name != keys[k].names[1]) continue;
      const Where where{p, li + 1};
      if (found_line[k] != 0) {
        throw InputError(p, li + 1, "key '" + std::string(name) + "' given twice (first on line " +
                                        std::to_string(found_line[k]) + ")");
      }
      const auto tokens = io_detail::split_ws(rest);
      if (tokens.size() != keys[k].count) {
        throw InputError(p, li + 1, "key '" + std::string(name) + "': expected " +
                                        std::to_string(keys[k].count) + " values, found " +
                                        std::to_string(tokens.size()));
      }
      for (std::size_t t = 0; t < tokens.size(); ++t) {
        values[k].push_back(io_detail::parse_double(
            tokens[t], where, std::string(name) + "[" + std::to_string(t) + "]"));
      }
      found_line[k] = li + 1;
      found_name[k] = std::string(name);
    }
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (found_line[k] == 0) {
      throw InputError(p, "missing key '" + std::string(keys[k].names[0]) + "' (or '" +
                              std::string(keys[k].names[1]) + "')");
    }
  }
  assign_row_major(calib.P0, values[0]);
  assign_row_major(calib.P1, values[1]);
  assign_row_major(calib.P2, values[2]);
  assign_row_major(calib.P3, values[3]);
  assign_row_major(calib.R0_rect, values[4]);
  assign_row_major(calib.Tr_velo_to_cam, values[5]);
  assign_row_major(calib.Tr_imu_to_velo, values[6]);
  // The rotations must be rotations (the files give them to ~1e-6): a zeroed or scaled one
  // would quietly change every transform built from it.
  const std::array<std::pair<std::size_t, Mat3>, 3> rotations{{{4, calib.R0_rect},
                                                               {5, calib.Tr_velo_to_cam.leftCols<3>()},
                                                               {6, calib.Tr_imu_to_velo.leftCols<3>()}}};
  for (const auto& [k, R] : rotations) {
    const double off = (R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!(off <= 1e-3) || !(R.determinant() > 0.0)) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "max |R R^T - I| = %.3g, det = %.3g", off, R.determinant());
      throw InputError(p, found_line[k], "key '" + found_name[k] + "': its 3x3 rotation is not a rotation (" + buf + ")");
    }
  }
  return calib;
}

void write_kitti_calib(const std::filesystem::path& path, const KittiCalib& calib) {
  std::string out;
  append_row_major(out, "P0", calib.P0);
  append_row_major(out, "P1", calib.P1);
  append_row_major(out, "P2", calib.P2);
  append_row_major(out, "P3", calib.P3);
  append_row_major(out, "R0_rect", calib.R0_rect);
  append_row_major(out, "Tr_velo_to_cam", calib.Tr_velo_to_cam);
  append_row_major(out, "Tr_imu_to_velo", calib.Tr_imu_to_velo);
  io_detail::write_file(path, out);
}

Calibration to_calibration(const KittiCalib& calib, int image_width, int image_height) {
  Calibration c;
  c.T_lidar_imu = calib.T_lidar_imu();
  Camera cam;
  cam.P = calib.P2;
  cam.T_cam_lidar = calib.T_rect_lidar();
  cam.width = image_width;
  cam.height = image_height;
  c.camera = cam;
  return c;
}

}  // namespace liotrack
