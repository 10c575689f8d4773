#include "text_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "liotrack/core/errors.hpp"

namespace liotrack::io_detail {

namespace {

[[noreturn]] void fail(const Where& where, std::string_view field, std::string_view token,
                       std::string_view what) {
  throw InputError(where.path, where.line,
                   "field '" + std::string(field) + "': '" + std::string(token) + "' " + std::string(what));
}

}  // namespace

bool is_file(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path.string(), "cannot read file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  if (size > 0 && !in.read(bytes.data(), size)) throw InputError(path.string(), "cannot read file");
  return bytes;
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot open file for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write file");
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> split_ws(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_on(std::string_view line, char delim) {
  std::vector<std::string_view> tokens;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delim, start);
    if (end == std::string_view::npos) {
      tokens.push_back(trim(line.substr(start)));
      break;
    }
    tokens.push_back(trim(line.substr(start, end - start)));
    start = end + 1;
  }
  return tokens;
}

double parse_double(std::string_view token, const Where& where, std::string_view field,
                    bool allow_non_finite) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars rejects a leading '+'
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec == std::errc::invalid_argument || ptr != t.data() + t.size()) {
    fail(where, field, token, "is not a number");
  }
  if (ec == std::errc::result_out_of_range) fail(where, field, token, "is out of range");
  if (!allow_non_finite && !std::isfinite(v)) fail(where, field, token, "is not finite");
  return v;
}

long long parse_int(std::string_view token, const Where& where, std::string_view field) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec == std::errc::invalid_argument || ptr != t.data() + t.size()) {
    fail(where, field, token, "is not an integer");
  }
  if (ec == std::errc::result_out_of_range) fail(where, field, token, "is out of range");
  return v;
}

int parse_frame_index(std::string_view token, const Where& where, std::string_view field) {
  const long long v = parse_int(token, where, field);
  if (v < 0) fail(where, field, token, "is a negative frame index");
  if (v > kMaxFrameIndex) {
    fail(where, field, token, "is beyond the largest frame index " + std::to_string(kMaxFrameIndex));
  }
  return static_cast<int>(v);
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return format_double(v);
  char buf[512];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  return ec == std::errc() ? std::string(buf, ptr) : format_double(v);
}

void append_values(std::string& out, const double* v, std::size_t n, char sep) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out.push_back(sep);
    out += format_double(v[i]);
  }
}

}  // namespace liotrack::io_detail
