#pragma once
// Private: record headers of the bag format 2.0. A record is
//   int32 header_len | header | int32 data_len | data
// and a header is a sequence of fields `int32 field_len | name '=' value` (value binary).
// Op codes: 0x02 message data, 0x03 bag header, 0x04 index data, 0x05 chunk, 0x06 chunk info,
// 0x07 connection.

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bytes.hpp"

namespace liotrack::rosbag_detail {

enum Op : std::uint8_t {
  kOpMessage = 0x02,
  kOpBagHeader = 0x03,
  kOpIndexData = 0x04,
  kOpChunk = 0x05,
  kOpChunkInfo = 0x06,
  kOpConnection = 0x07,
};

inline constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
inline constexpr std::size_t kBagHeaderRecordSize = 4096;  // the bag header record is padded to this

struct HeaderField {
  std::string_view name;
  std::span<const std::uint8_t> value;
};

/// Parses header fields; throws Overrun (field length past the header) or
/// std::runtime_error (a field without '=').
inline std::vector<HeaderField> parse_header(std::span<const std::uint8_t> header) {
  std::vector<HeaderField> fields;
  ByteReader r(header);
  while (r.left() > 0) {
    const std::uint32_t len = r.u32("header field length");
    const auto f = r.bytes(len, "header field");
    const auto* eq = static_cast<const std::uint8_t*>(std::memchr(f.data(), '=', f.size()));
    if (!eq) throw std::runtime_error("header field without '='");
    const auto name_len = static_cast<std::size_t>(eq - f.data());
    fields.push_back({std::string_view(reinterpret_cast<const char*>(f.data()), name_len), f.subspan(name_len + 1)});
  }
  return fields;
}

inline std::optional<std::span<const std::uint8_t>> find_field(const std::vector<HeaderField>& fields,
                                                               std::string_view name) {
  for (const auto& f : fields) {
    if (f.name == name) return f.value;
  }
  return std::nullopt;
}

/// A field of a fixed-size binary type; throws std::runtime_error when missing or of the wrong size.
template <class T>
T field_as(const std::vector<HeaderField>& fields, std::string_view name) {
  const auto v = find_field(fields, name);
  if (!v) throw std::runtime_error("record header has no '" + std::string(name) + "' field");
  if (v->size() != sizeof(T)) {
    throw std::runtime_error("record header field '" + std::string(name) + "' has " + std::to_string(v->size()) +
                             " bytes, expected " + std::to_string(sizeof(T)));
  }
  T out;
  std::memcpy(&out, v->data(), sizeof(T));
  return out;
}

inline std::string field_string(const std::vector<HeaderField>& fields, std::string_view name) {
  const auto v = find_field(fields, name);
  if (!v) return {};
  return {reinterpret_cast<const char*>(v->data()), v->size()};
}

/// Time field (uint32 sec, uint32 nsec) as nanoseconds.
inline std::int64_t field_time(const std::vector<HeaderField>& fields, std::string_view name) {
  const auto t = field_as<std::uint64_t>(fields, name);
  return static_cast<std::int64_t>(t & 0xffffffffu) * 1000000000LL + static_cast<std::int64_t>(t >> 32);
}

/// Builds a record header.
class HeaderBuilder {
 public:
  template <class T>
  HeaderBuilder& add(std::string_view name, T v) {
    return add_bytes(name, &v, sizeof(T));
  }
  HeaderBuilder& add_string(std::string_view name, std::string_view v) { return add_bytes(name, v.data(), v.size()); }
  HeaderBuilder& add_time(std::string_view name, std::int64_t t_ns) {
    const std::uint64_t v = static_cast<std::uint64_t>(t_ns / 1000000000LL) |
                            (static_cast<std::uint64_t>(t_ns % 1000000000LL) << 32);
    return add(name, v);
  }
  HeaderBuilder& add_bytes(std::string_view name, const void* v, std::size_t n) {
    w_.u32(static_cast<std::uint32_t>(name.size() + 1 + n));
    w_.bytes(name.data(), name.size());
    w_.u8('=');
    w_.bytes(v, n);
    return *this;
  }
  std::vector<std::uint8_t>& bytes() { return w_.buffer(); }

 private:
  ByteWriter w_;
};

}  // namespace liotrack::rosbag_detail
