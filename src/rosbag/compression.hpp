#pragma once
// Private: the chunk codecs of the bag format ("none", "bz2", "lz4"). lz4 chunks use the
// roslz4 frame of Debian's libroslz4 (the reference implementation), bz2 chunks libbz2.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace liotrack::rosbag_detail {

/// Decompresses a chunk to exactly `size` bytes; throws std::runtime_error describing the
/// problem (unknown compression, corrupt data, wrong size).
std::vector<std::uint8_t> decompress(std::string_view compression, std::span<const std::uint8_t> data,
                                     std::uint32_t size);

/// Compresses a chunk; "none" returns a copy. Throws std::invalid_argument for an unknown name.
std::vector<std::uint8_t> compress(std::string_view compression, std::span<const std::uint8_t> data);

}  // namespace liotrack::rosbag_detail
