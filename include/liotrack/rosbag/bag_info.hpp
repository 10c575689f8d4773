#pragma once
// `liotrack info FILE.bag`: topics, types, counts, rates and the time span of a bag, from its
// index only (no message is decoded, compressed chunks are not decompressed unless the bag is
// unindexed).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"

namespace liotrack {

struct BagTopicInfo {
  std::string topic;
  std::string type;
  std::size_t count = 0;
  double rate = 0.0;     ///< Hz, (count - 1) / (last - first) of the record times; 0 for < 2 messages
  double first = 0.0;    ///< s since 1970, record time
  double last = 0.0;     ///< s since 1970
  std::size_t connections = 1;
};

struct BagInfo {
  std::filesystem::path path;
  std::uint64_t file_size = 0;   ///< bytes
  std::size_t messages = 0;
  std::size_t chunks = 0;
  std::size_t chunks_bz2 = 0;
  std::size_t chunks_lz4 = 0;
  bool indexed = true;           ///< false: no index section (an unfinished or cut recording)
  double start = 0.0;            ///< s since 1970, earliest record time
  double end = 0.0;              ///< s since 1970, latest record time
  std::vector<BagTopicInfo> topics;  ///< sorted by topic name

  [[nodiscard]] double duration() const { return end - start; }
};

/// Reads the bag's index. Throws InputError as BagReader does; skips go to `warnings`.
BagInfo read_bag_info(const std::filesystem::path& path, const WarningSink& warnings = {});

/// A `rosbag info`-like text (path, duration, start/end, size, messages, compression, one line a
/// topic with its count, rate and type), lines separated by '\n'.
std::string format_bag_info(const BagInfo& info);

}  // namespace liotrack
