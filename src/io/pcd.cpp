#include "liotrack/io/pcd.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "cloud_fields.hpp"
#include "liotrack/core/errors.hpp"
#include "liotrack/io/lzf.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using io_detail::CloudField;
using io_detail::Scalar;

struct Parsed {
  PcdHeader header;
  std::size_t data_offset = 0;  // first byte after the DATA line
  std::size_t data_line = 0;    // 1-based line number of the DATA line
};

Scalar scalar_of(const PcdField& f, const std::string& path, std::size_t line) {
  if (f.type == 'F' && f.size == 4) return Scalar::F32;
  if (f.type == 'F' && f.size == 8) return Scalar::F64;
  if (f.type == 'I' || f.type == 'U') {
    const bool u = f.type == 'U';
    switch (f.size) {
      case 1: return u ? Scalar::U8 : Scalar::I8;
      case 2: return u ? Scalar::U16 : Scalar::I16;
      case 4: return u ? Scalar::U32 : Scalar::I32;
      case 8: return u ? Scalar::U64 : Scalar::I64;
      default: break;
    }
  }
  throw InputError(path, line, "field '" + f.name + "': unsupported SIZE " + std::to_string(f.size) + " with TYPE " +
                                   std::string(1, f.type));
}

Parsed parse_header(const std::string& bytes, const std::string& path) {
  Parsed out;
  PcdHeader& h = out.header;
  std::vector<std::string> names;
  std::vector<long long> sizes;
  std::vector<char> types;
  std::vector<long long> counts;
  bool have_width = false;
  bool have_points = false;
  std::size_t line_no = 0;
  std::size_t size_line = 0;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    const bool last = end == std::string::npos;
    if (last) end = bytes.size();
    const std::string_view line = io_detail::trim(std::string_view(bytes).substr(pos, end - pos));
    ++line_no;
    pos = last ? end : end + 1;
    if (line.empty() || line.front() == '#') continue;
    const auto tok = io_detail::split_ws(line);
    const std::string_view key = tok[0];
    const io_detail::Where at{path, line_no};
    const auto ints = [&](std::vector<long long>& dst, const char* name) {
      for (std::size_t i = 1; i < tok.size(); ++i) dst.push_back(io_detail::parse_int(tok[i], at, name));
    };
    if (key == "VERSION") {
      h.version = tok.size() > 1 ? std::string(tok[1]) : std::string();
    } else if (key == "FIELDS") {
      for (std::size_t i = 1; i < tok.size(); ++i) names.emplace_back(tok[i]);
    } else if (key == "SIZE") {
      ints(sizes, "SIZE");
      size_line = line_no;
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < tok.size(); ++i) {
        if (tok[i].size() != 1 || (tok[i][0] != 'F' && tok[i][0] != 'I' && tok[i][0] != 'U')) {
          throw InputError(path, line_no, "field 'TYPE': '" + std::string(tok[i]) + "' is not F, I or U");
        }
        types.push_back(tok[i][0]);
      }
    } else if (key == "COUNT") {
      ints(counts, "COUNT");
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (tok.size() != 2) throw InputError(path, line_no, std::string(key) + " needs one value");
      const long long v = io_detail::parse_int(tok[1], at, key);
      if (v < 0) throw InputError(path, line_no, "field '" + std::string(key) + "': negative");
      if (key == "WIDTH") { h.width = static_cast<std::size_t>(v); have_width = true; }
      if (key == "HEIGHT") h.height = static_cast<std::size_t>(v);
      if (key == "POINTS") { h.points = static_cast<std::size_t>(v); have_points = true; }
    } else if (key == "VIEWPOINT") {
      // The sensor pose; liotrack clouds live in the frame of their owner, so it is not used.
    } else if (key == "DATA") {
      if (tok.size() != 2 || (tok[1] != "ascii" && tok[1] != "binary" && tok[1] != "binary_compressed")) {
        throw InputError(path, line_no, "field 'DATA': expected ascii, binary or binary_compressed");
      }
      h.data = std::string(tok[1]);
      out.data_offset = pos;
      out.data_line = line_no;
      break;
    } else {
      throw InputError(path, line_no, "unknown header entry '" + std::string(key) + "'");
    }
  }
  if (h.data.empty()) throw InputError(path, "no DATA line: not a PCD file or a truncated header");
  if (names.empty()) throw InputError(path, "no FIELDS in the header");
  if (sizes.size() != names.size() || types.size() != names.size()) {
    throw InputError(path, size_line, "FIELDS, SIZE and TYPE list different numbers of fields");
  }
  if (counts.empty()) counts.assign(names.size(), 1);
  if (counts.size() != names.size()) throw InputError(path, "COUNT lists a different number of fields than FIELDS");
  if (!have_width) throw InputError(path, "no WIDTH in the header");
  if (!have_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    throw InputError(path, "POINTS (" + std::to_string(h.points) + ") is not WIDTH x HEIGHT (" +
                               std::to_string(h.width) + " x " + std::to_string(h.height) + ")");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (counts[i] < 1) throw InputError(path, "field '" + names[i] + "': COUNT must be >= 1");
    PcdField f{names[i], static_cast<int>(sizes[i]), types[i], static_cast<int>(counts[i])};
    scalar_of(f, path, size_line);  // validates the size/type pair
    h.fields.push_back(f);
  }
  return out;
}

// Where each file field goes.
struct Layout {
  std::vector<CloudField> target;
  std::vector<Scalar> scalar;
  std::vector<std::size_t> bytes;   // size * count
  std::vector<std::size_t> offset;  // within a point record
  std::size_t point_step = 0;
  bool present[8] = {};
};

Layout make_layout(const PcdHeader& h, const std::string& path) {
  Layout L;
  for (const PcdField& f : h.fields) {
    const CloudField c = io_detail::cloud_field(f.name);
    const auto ci = static_cast<std::size_t>(c);
    if (c != CloudField::Other && L.present[ci]) throw InputError(path, "field '" + f.name + "' appears twice");
    if (c != CloudField::Other) L.present[ci] = true;
    L.target.push_back(c);
    L.scalar.push_back(scalar_of(f, path, 0));
    L.offset.push_back(L.point_step);
    L.bytes.push_back(static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count));
    L.point_step += L.bytes.back();
  }
  if (!(L.present[0] && L.present[1] && L.present[2])) throw InputError(path, "the cloud has no x, y and z fields");
  return L;
}

void store_or_throw(PointCloud& cloud, std::size_t i, CloudField f, double v, const std::string& path,
                    std::size_t line, const std::string& field) {
  if (auto err = io_detail::store(cloud, i, f, v)) {
    throw InputError(path, line, "field '" + field + "', point " + std::to_string(i) + ": " + *err);
  }
}


// One field of every point: the element type is dispatched once per field, not per value.
template <class T, class Set>
void column(const char* base, std::size_t stride, std::size_t n, Set&& set) {
  for (std::size_t i = 0; i < n; ++i) {
    T v;
    std::memcpy(&v, base + i * stride, sizeof(T));
    set(i, v);
  }
}

template <class Set>
void column_of(Scalar s, const char* base, std::size_t stride, std::size_t n, Set&& set) {
  switch (s) {
    case Scalar::I8: column<std::int8_t>(base, stride, n, set); break;
    case Scalar::U8: column<std::uint8_t>(base, stride, n, set); break;
    case Scalar::I16: column<std::int16_t>(base, stride, n, set); break;
    case Scalar::U16: column<std::uint16_t>(base, stride, n, set); break;
    case Scalar::I32: column<std::int32_t>(base, stride, n, set); break;
    case Scalar::U32: column<std::uint32_t>(base, stride, n, set); break;
    case Scalar::I64: column<std::int64_t>(base, stride, n, set); break;
    case Scalar::U64: column<std::uint64_t>(base, stride, n, set); break;
    case Scalar::F32: column<float>(base, stride, n, set); break;
    case Scalar::F64: column<double>(base, stride, n, set); break;
  }
}

void read_column(PointCloud& cloud, const char* base, std::size_t stride, std::size_t n, Scalar s, CloudField f,
                 const std::string& path, const std::string& name) {
  switch (f) {
    case CloudField::X:
      column_of(s, base, stride, n, [&](std::size_t i, auto v) { cloud.points[i].x() = static_cast<double>(v); });
      break;
    case CloudField::Y:
      column_of(s, base, stride, n, [&](std::size_t i, auto v) { cloud.points[i].y() = static_cast<double>(v); });
      break;
    case CloudField::Z:
      column_of(s, base, stride, n, [&](std::size_t i, auto v) { cloud.points[i].z() = static_cast<double>(v); });
      break;
    case CloudField::Intensity:
      column_of(s, base, stride, n, [&](std::size_t i, auto v) { cloud.intensity[i] = static_cast<float>(v); });
      break;
    case CloudField::Time:
      column_of(s, base, stride, n, [&](std::size_t i, auto v) { cloud.time[i] = static_cast<float>(v); });
      break;
    default:  // integer fields: range-checked
      column_of(s, base, stride, n, [&](std::size_t i, auto v) {
        store_or_throw(cloud, i, f, static_cast<double>(v), path, 0, name);
      });
      break;
  }
}
}  // namespace

PcdHeader read_pcd_header(const std::filesystem::path& path) {
  const std::string p = path.string();
  return parse_header(io_detail::read_file(path), p).header;
}

PointCloud read_pcd(const std::filesystem::path& path, const PcdReadOptions& options, const WarningSink& warnings) {
  const std::string p = path.string();
  const std::string bytes = io_detail::read_file(path);
  const Parsed parsed = parse_header(bytes, p);
  const PcdHeader& h = parsed.header;
  const Layout L = make_layout(h, p);
  const std::size_t n = h.points;
  PointCloud cloud;
  io_detail::allocate(cloud, n, L.present);

  if (h.data == "ascii") {
    const auto lines = io_detail::split_lines(std::string_view(bytes).substr(parsed.data_offset));
    std::size_t i = 0;
    std::size_t per_point = 0;
    for (const PcdField& f : h.fields) per_point += static_cast<std::size_t>(f.count);
    for (std::size_t li = 0; li < lines.size(); ++li) {
      const auto tok = io_detail::split_ws(lines[li]);
      if (tok.empty()) continue;
      const std::size_t line_no = parsed.data_line + 1 + li;
      if (i >= n) throw InputError(p, line_no, "more point lines than POINTS (" + std::to_string(n) + ")");
      if (tok.size() != per_point) {
        throw InputError(p, line_no, "expected " + std::to_string(per_point) + " values, found " +
                                         std::to_string(tok.size()));
      }
      std::size_t t = 0;
      for (std::size_t k = 0; k < h.fields.size(); ++k) {
        const double v = io_detail::parse_double(tok[t], io_detail::Where{p, line_no}, h.fields[k].name, true);
        if (L.target[k] != CloudField::Other) store_or_throw(cloud, i, L.target[k], v, p, line_no, h.fields[k].name);
        t += static_cast<std::size_t>(h.fields[k].count);
      }
      ++i;
    }
    if (i != n) {
      throw InputError(p, "truncated: " + std::to_string(i) + " point lines for POINTS " + std::to_string(n));
    }
  } else {
    std::string decompressed;
    std::string_view data = std::string_view(bytes).substr(parsed.data_offset);
    const std::size_t expected = n * L.point_step;
    bool field_major = false;
    if (h.data == "binary_compressed") {
      if (data.size() < 8) throw InputError(p, "truncated: binary_compressed data without its two sizes");
      std::uint32_t sizes[2];
      std::memcpy(sizes, data.data(), 8);
      if (sizes[1] != expected) {
        throw InputError(p, "binary_compressed: uncompressed size " + std::to_string(sizes[1]) + " is not POINTS x " +
                                "point size = " + std::to_string(expected));
      }
      if (sizes[0] > data.size() - 8) {
        throw InputError(p, "truncated: compressed size " + std::to_string(sizes[0]) + " but " +
                                std::to_string(data.size() - 8) + " bytes follow");
      }
      try {
        decompressed = lzf_decompress(data.substr(8, sizes[0]), expected);
      } catch (const std::invalid_argument& e) {
        throw InputError(p, std::string("binary_compressed: corrupt data (") + e.what() + ")");
      }
      data = decompressed;
      field_major = true;  // PCL stores each field for all points, one field after the other
    } else if (data.size() < expected) {
      throw InputError(p, "truncated: " + std::to_string(data.size()) + " bytes of point data for " +
                              std::to_string(n) + " points of " + std::to_string(L.point_step) + " bytes");
    }
    std::vector<std::size_t> block(h.fields.size(), 0);  // field-major: start of each field's block
    for (std::size_t k = 1; k < h.fields.size(); ++k) block[k] = block[k - 1] + n * L.bytes[k - 1];
    for (std::size_t k = 0; k < h.fields.size(); ++k) {
      if (L.target[k] == CloudField::Other) continue;
      const char* base = data.data() + (field_major ? block[k] : L.offset[k]);
      const std::size_t stride = field_major ? L.bytes[k] : L.point_step;
      read_column(cloud, base, stride, n, L.scalar[k], L.target[k], p, h.fields[k].name);
    }
  }
  if (options.drop_non_finite) {
    const std::size_t dropped = cloud.remove_non_finite();
    if (dropped > 0) {
      warn(warnings, p + ": dropped " + std::to_string(dropped) + " of " + std::to_string(n) +
                         " points with a non-finite coordinate");
    }
  }
  return cloud;
}

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, const PcdWriteOptions& options) {
  cloud.check_consistent();
  const char* xyz_size = options.double_xyz ? "8" : "4";
  std::string fields = "x y z";
  std::string sizes = std::string(xyz_size) + ' ' + xyz_size + ' ' + xyz_size;
  std::string types = "F F F";
  std::string counts = "1 1 1";
  const auto add = [&](const char* name, const char* size, const char* type) {
    fields += std::string(" ") + name;
    sizes += std::string(" ") + size;
    types += std::string(" ") + type;
    counts += " 1";
  };
  if (cloud.has_intensity()) add("intensity", "4", "F");
  if (cloud.has_time()) add("time", "4", "F");
  if (cloud.has_ring()) add("ring", "2", "U");
  if (cloud.has_label()) add("label", "4", "I");
  if (cloud.has_semantic()) add("semantic", "1", "U");
  const std::string n = std::to_string(cloud.size());
  std::string out = "# .PCD v0.7 - Point Cloud Data file format (liotrack)\nVERSION 0.7\nFIELDS " + fields +
                    "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\nWIDTH " + n +
                    "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA binary\n";
  out.reserve(out.size() + cloud.size() * 40);
  for (std::size_t i = 0; i < cloud.size(); ++i) io_detail::append_point_record(out, cloud, i, options.double_xyz);
  io_detail::write_file(path, out);
}

}  // namespace liotrack
