#pragma once
// Private: little-endian byte cursors for the ROS 1 serialisation (bag records and messages).
// ROS 1 serialises every scalar little-endian, strings and variable arrays with a uint32
// length prefix, fixed arrays without one, time/duration as two 32-bit integers.

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace liotrack::rosbag_detail {

static_assert(std::endian::native == std::endian::little, "the bag codecs assume a little-endian host");

/// Thrown by ByteReader when a read would pass the end; callers turn it into an InputError
/// that names the file, the topic and what was being read.
struct Overrun : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteReader {
 public:
  ByteReader() = default;
  explicit ByteReader(std::span<const std::uint8_t> bytes) : p_(bytes.data()), n_(bytes.size()) {}

  [[nodiscard]] std::size_t pos() const { return pos_; }
  [[nodiscard]] std::size_t left() const { return n_ - pos_; }
  [[nodiscard]] const std::uint8_t* here() const { return p_ + pos_; }

  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::uint8_t u8(const char* what) { return get<std::uint8_t>(what); }
  std::uint32_t u32(const char* what) { return get<std::uint32_t>(what); }
  std::int32_t i32(const char* what) { return get<std::int32_t>(what); }
  double f64(const char* what) { return get<double>(what); }
  float f32(const char* what) { return get<float>(what); }
  /// A ROS time (uint32 sec, uint32 nsec) as nanoseconds.
  std::int64_t time_ns(const char* what) {
    const std::uint32_t sec = u32(what);
    const std::uint32_t nsec = u32(what);
    return static_cast<std::int64_t>(sec) * 1000000000LL + nsec;
  }
  std::span<const std::uint8_t> bytes(std::size_t n, const char* what) {
    need(n, what);
    const std::span<const std::uint8_t> s(p_ + pos_, n);
    pos_ += n;
    return s;
  }
  /// uint32 length + bytes.
  std::string_view string(const char* what) {
    const std::uint32_t n = u32(what);
    const auto s = bytes(n, what);
    return {reinterpret_cast<const char*>(s.data()), s.size()};
  }
  void skip(std::size_t n, const char* what) { need(n, what); pos_ += n; }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > n_ - pos_) {
      throw Overrun(std::string(what) + ": needs " + std::to_string(n) + " bytes at offset " +
                    std::to_string(pos_) + ", only " + std::to_string(n_ - pos_) + " left");
    }
  }
  const std::uint8_t* p_ = nullptr;
  std::size_t n_ = 0;
  std::size_t pos_ = 0;
};

class ByteWriter {
 public:
  template <class T>
  void put(T v) {
    const std::size_t at = buf_.size();
    buf_.resize(at + sizeof(T));
    std::memcpy(buf_.data() + at, &v, sizeof(T));
  }
  void u8(std::uint8_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void i32(std::int32_t v) { put(v); }
  void f64(double v) { put(v); }
  void f32(float v) { put(v); }
  void time_ns(std::int64_t t) {
    u32(static_cast<std::uint32_t>(t / 1000000000LL));
    u32(static_cast<std::uint32_t>(t % 1000000000LL));
  }
  void bytes(const void* data, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(data);
    buf_.insert(buf_.end(), b, b + n);
  }
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  /// Reserves a uint32 to be filled in later (a length prefix); returns its position.
  std::size_t placeholder() {
    const std::size_t at = buf_.size();
    u32(0);
    return at;
  }
  void patch_u32(std::size_t at, std::uint32_t v) { std::memcpy(buf_.data() + at, &v, 4); }

  [[nodiscard]] std::size_t size() const { return buf_.size(); }
  std::vector<std::uint8_t>& buffer() { return buf_; }
  std::vector<std::uint8_t> take() { return std::move(buf_); }

 private:
  std::vector<std::uint8_t> buf_;
};

}  // namespace liotrack::rosbag_detail
