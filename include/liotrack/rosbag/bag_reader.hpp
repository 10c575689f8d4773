#pragma once
// Reading the ROS 1 bag format 2.0 (http://wiki.ros.org/Bags/Format/2.0): the container only —
// connections, an index of every message, and the serialised bytes of one message. The message
// codecs are in point_cloud2.hpp and ros_messages.hpp.
//
// Opening scans the top-level records once (chunk headers and the index records that follow
// each chunk; chunk data is skipped, not read), so it is fast and does not trust the index at
// the end of the file. Documented skips, each reported once through the WarningSink:
//   - a bag that ends mid-record (a recording that was killed, a copy cut short): the complete
//     messages of an uncompressed last chunk are kept, a compressed last chunk is dropped;
//   - a chunk without its index records, or a bag without the connection records at the end:
//     the chunk is decompressed and indexed from its own records;
//   - messages of an unknown connection, unknown record types.
// Everything else that cannot be read (no "#ROSBAG V2.0" magic, a record length or header
// field that overruns, a corrupt compressed chunk, an unsupported compression) is an InputError
// naming the file, the byte offset and, where there is one, the topic.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"

namespace liotrack {

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;                ///< "sensor_msgs/PointCloud2"
  std::string md5sum;
  std::string message_definition;
  std::string callerid;            ///< empty when absent
  bool latching = false;
};

/// One message in the index. Entries are sorted by (record time, position in the file).
struct BagIndexEntry {
  std::uint32_t connection = 0;    ///< index into BagReader::connections()
  std::int64_t time_ns = 0;        ///< record (receive) time, ns since 1970
  std::uint32_t chunk = 0;         ///< index into BagReader::chunks()
  std::uint32_t offset = 0;        ///< byte offset of the record in the uncompressed chunk
};

struct BagChunk {
  std::uint64_t data_pos = 0;      ///< file offset of the chunk's (compressed) data
  std::uint32_t data_size = 0;     ///< bytes in the file
  std::uint32_t size = 0;          ///< bytes uncompressed
  std::string compression;         ///< "none", "bz2" or "lz4"
  bool complete = true;            ///< false for the recovered part of a truncated last chunk
};

class BagReader {
 public:
  /// Opens and indexes the bag. Throws InputError (see above).
  explicit BagReader(const std::filesystem::path& path, const WarningSink& warnings = {});
  ~BagReader();
  BagReader(BagReader&&) noexcept;
  BagReader& operator=(BagReader&&) noexcept;

  [[nodiscard]] const std::filesystem::path& path() const;
  [[nodiscard]] std::uint64_t file_size() const;
  [[nodiscard]] const std::vector<BagConnection>& connections() const;
  [[nodiscard]] const std::vector<BagChunk>& chunks() const;
  [[nodiscard]] const std::vector<BagIndexEntry>& index() const;
  /// Whether the bag had its index section (connections and chunk infos at index_pos).
  [[nodiscard]] bool indexed() const;

  /// Connection ids whose topic is `topic` (a topic can have several, e.g. two recorders).
  [[nodiscard]] std::vector<std::uint32_t> connections_of(const std::string& topic) const;
  /// The index entries of these connections, in index order.
  [[nodiscard]] std::vector<BagIndexEntry> entries_of(const std::vector<std::uint32_t>& connections) const;

  /// The serialised message of an entry (a copy: safe to call from several threads).
  /// Throws InputError naming the topic when the chunk or record is corrupt.
  [[nodiscard]] std::vector<std::uint8_t> read(const BagIndexEntry& entry) const;
  /// At most `max_bytes` leading bytes of the message (reads only those for an uncompressed
  /// chunk; used to read header stamps without reading whole point clouds).
  [[nodiscard]] std::vector<std::uint8_t> read_prefix(const BagIndexEntry& entry,
                                                      std::size_t max_bytes) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace liotrack
