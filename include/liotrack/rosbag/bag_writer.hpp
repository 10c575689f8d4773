#pragma once
// Writing the ROS 1 bag format 2.0: chunks of messages, each followed by its index records,
// then the connection and chunk-info records at the end, so that rosbag (Python and C++), RViz
// tools and Foxglove Studio open the file indexed. The message codecs are in ros_messages.hpp.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "liotrack/core/config.hpp"

namespace liotrack {

enum class BagCompression : std::uint8_t { None, Bz2, Lz4 };
inline constexpr EnumNames<BagCompression, 3> kBagCompressionNames{
    {{BagCompression::None, "none"}, {BagCompression::Bz2, "bz2"}, {BagCompression::Lz4, "lz4"}}};

struct BagWriterConfig {
  BagCompression compression = BagCompression::None;
  std::size_t chunk_size = 768 * 1024;  ///< bytes of uncompressed messages per chunk (rosbag's default)

  template <class V>
  void fields(V& v) {
    v("compression", compression, "none|bz2|lz4, chunk compression", kBagCompressionNames);
    v("chunk_size", chunk_size, "bytes of uncompressed messages per chunk");
  }
  void validate() const;
};

class BagWriter {
 public:
  /// Creates (truncates) the file. Throws InputError when it cannot be created.
  explicit BagWriter(const std::filesystem::path& path, const BagWriterConfig& config = {});
  /// Closes the bag if close() was not called (errors are then swallowed: call close()).
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// A connection (topic + type); md5sum and definition are those of the message type, e.g.
  /// from ros_messages.hpp. Returns its id for write(). A connection without messages is not
  /// written to the file.
  std::uint32_t add_connection(const std::string& topic, const std::string& type, const std::string& md5sum,
                               const std::string& message_definition, bool latching = false);
  /// A connection of a type liotrack knows (ros_messages.hpp lists them); std::invalid_argument
  /// for another type.
  std::uint32_t add_connection(const std::string& topic, const std::string& type, bool latching = false);

  /// Appends one serialised message with its record time (ns since 1970, >= 0). Messages may
  /// come in any time order (the index is sorted by readers).
  void write(std::uint32_t connection, std::int64_t time_ns, std::span<const std::uint8_t> message);

  /// Flushes the last chunk, writes the index and the final bag header. Throws InputError on
  /// an I/O error. Further writes are std::logic_error.
  void close();

  [[nodiscard]] std::size_t message_count() const;
  [[nodiscard]] const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// ROS time (sec, nsec) of a time in seconds, rounded to the nanosecond; throws
/// std::invalid_argument for a negative, non-finite or too large (> 2^32 s) time.
std::int64_t to_ros_ns(double t);

}  // namespace liotrack
