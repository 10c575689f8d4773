#include "liotrack/io/ply.hpp"

#include <optional>
#include <string>
#include <vector>

#include "cloud_fields.hpp"
#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using io_detail::CloudField;
using io_detail::Scalar;

std::optional<Scalar> ply_scalar(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::I8;
  if (t == "uchar" || t == "uint8") return Scalar::U8;
  if (t == "short" || t == "int16") return Scalar::I16;
  if (t == "ushort" || t == "uint16") return Scalar::U16;
  if (t == "int" || t == "int32") return Scalar::I32;
  if (t == "uint" || t == "uint32") return Scalar::U32;
  if (t == "float" || t == "float32") return Scalar::F32;
  if (t == "double" || t == "float64") return Scalar::F64;
  return std::nullopt;
}

struct Property {
  std::string name;
  Scalar type = Scalar::F32;
  bool is_list = false;
  Scalar count_type = Scalar::U8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

}  // namespace

void write_ply(const std::filesystem::path& path, const PointCloud& cloud, const PlyWriteOptions& options) {
  cloud.check_consistent();
  const char* t = options.double_xyz ? "double" : "float";
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by liotrack\nelement vertex " +
                    std::to_string(cloud.size()) + "\nproperty " + t + " x\nproperty " + t + " y\nproperty " + t +
                    " z\n";
  if (cloud.has_intensity()) out += "property float intensity\n";
  if (cloud.has_time()) out += "property float time\n";
  if (cloud.has_ring()) out += "property ushort ring\n";
  if (cloud.has_label()) out += "property int label\n";
  if (cloud.has_semantic()) out += "property uchar semantic\n";
  out += "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) io_detail::append_point_record(out, cloud, i, options.double_xyz);
  io_detail::write_file(path, out);
}

PointCloud read_ply(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string bytes = io_detail::read_file(path);
  // Header.
  std::vector<Element> elements;
  std::string format;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  bool ended = false;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    const std::string_view line = io_detail::trim(std::string_view(bytes).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    const auto tok = io_detail::split_ws(line);
    if (line_no == 1) {
      if (line != "ply") throw InputError(p, 1, "not a PLY file (first line is not 'ply')");
      continue;
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian")) {
        throw InputError(p, line_no, "field 'format': expected ascii, binary_little_endian or binary_big_endian");
      }
      format = std::string(tok[1]);
    } else if (tok[0] == "element") {
      if (tok.size() != 3) throw InputError(p, line_no, "element needs a name and a count");
      const long long c = io_detail::parse_int(tok[2], io_detail::Where{p, line_no}, "element count");
      if (c < 0) throw InputError(p, line_no, "field 'element count': negative");
      elements.push_back({std::string(tok[1]), static_cast<std::size_t>(c), {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) throw InputError(p, line_no, "property before any element");
      Property prop;
      if (tok.size() == 5 && tok[1] == "list") {
        const auto ct = ply_scalar(tok[2]);
        const auto it = ply_scalar(tok[3]);
        if (!ct || !it) throw InputError(p, line_no, "unknown list property type");
        prop = {std::string(tok[4]), *it, true, *ct};
      } else if (tok.size() == 3) {
        const auto st = ply_scalar(tok[1]);
        if (!st) throw InputError(p, line_no, "field 'property': unknown type '" + std::string(tok[1]) + "'");
        prop = {std::string(tok[2]), *st, false, Scalar::U8};
      } else {
        throw InputError(p, line_no, "malformed property line");
      }
      elements.back().properties.push_back(prop);
    } else {
      throw InputError(p, line_no, "unknown header line '" + std::string(tok[0]) + "'");
    }
  }
  if (!ended) throw InputError(p, "no end_header: truncated header");
  if (format.empty()) throw InputError(p, "no format line");
  std::size_t vi = elements.size();
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (elements[e].name == "vertex") { vi = e; break; }
  }
  if (vi == elements.size()) throw InputError(p, "no vertex element");
  const Element& vertex = elements[vi];
  bool present[8] = {};
  std::vector<CloudField> target;
  for (const Property& prop : vertex.properties) {
    const CloudField c = prop.is_list ? CloudField::Other : io_detail::cloud_field(prop.name);
    if (c != CloudField::Other) present[static_cast<std::size_t>(c)] = true;
    target.push_back(c);
  }
  if (!(present[0] && present[1] && present[2])) throw InputError(p, "the vertex element has no x, y and z");
  PointCloud cloud;
  io_detail::allocate(cloud, vertex.count, present);

  const auto store = [&](std::size_t i, CloudField f, double v, std::size_t line, const std::string& name) {
    if (auto err = io_detail::store(cloud, i, f, v)) {
      throw InputError(p, line, "property '" + name + "', vertex " + std::to_string(i) + ": " + *err);
    }
  };
  if (format == "ascii") {
    const auto lines = io_detail::split_lines(std::string_view(bytes).substr(pos));
    std::size_t li = 0;
    const auto next_line = [&]() -> std::vector<std::string_view> {
      while (li < lines.size()) {
        auto tok = io_detail::split_ws(lines[li++]);
        if (!tok.empty()) return tok;
      }
      throw InputError(p, "truncated: fewer element lines than the header announces");
    };
    for (std::size_t e = 0; e <= vi; ++e) {
      for (std::size_t i = 0; i < elements[e].count; ++i) {
        const auto tok = next_line();
        if (e < vi) continue;  // one line per instance of a skipped element
        const std::size_t ln = line_no + li;
        std::size_t t = 0;
        for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
          const Property& prop = vertex.properties[k];
          if (t >= tok.size()) throw InputError(p, ln, "too few values for vertex " + std::to_string(i));
          if (prop.is_list) {
            const long long c = io_detail::parse_int(tok[t], io_detail::Where{p, ln}, prop.name);
            t += 1 + static_cast<std::size_t>(std::max(0LL, c));
            continue;
          }
          const double v = io_detail::parse_double(tok[t++], io_detail::Where{p, ln}, prop.name, true);
          if (target[k] != CloudField::Other) store(i, target[k], v, ln, prop.name);
        }
        if (t != tok.size()) throw InputError(p, ln, "too many values for vertex " + std::to_string(i));
      }
    }
  } else {
    const bool swap = format == "binary_big_endian";
    std::size_t at = pos;
    const auto need = [&](std::size_t n) {
      if (at + n > bytes.size()) throw InputError(p, "truncated: the data ends inside element data");
    };
    for (std::size_t e = 0; e <= vi; ++e) {
      for (std::size_t i = 0; i < elements[e].count; ++i) {
        for (std::size_t k = 0; k < elements[e].properties.size(); ++k) {
          const Property& prop = elements[e].properties[k];
          if (prop.is_list) {
            need(io_detail::scalar_size(prop.count_type));
            const double c = io_detail::read_scalar(bytes.data() + at, prop.count_type, swap);
            at += io_detail::scalar_size(prop.count_type);
            if (c < 0) throw InputError(p, "negative list length in element '" + elements[e].name + "'");
            const std::size_t skip = static_cast<std::size_t>(c) * io_detail::scalar_size(prop.type);
            need(skip);
            at += skip;
            continue;
          }
          const std::size_t sz = io_detail::scalar_size(prop.type);
          need(sz);
          if (e == vi && target[k] != CloudField::Other) {
            store(i, target[k], io_detail::read_scalar(bytes.data() + at, prop.type, swap), 0, prop.name);
          }
          at += sz;
        }
      }
    }
  }
  return cloud;
}

}  // namespace liotrack
