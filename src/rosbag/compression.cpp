#include "compression.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <stdexcept>

namespace liotrack::rosbag_detail {

namespace {

// Both C APIs take non-const pointers for their input; they do not write to it.
char* as_chars(std::span<const std::uint8_t> s) {
  return const_cast<char*>(reinterpret_cast<const char*>(s.data()));
}

}  // namespace

std::vector<std::uint8_t> decompress(std::string_view compression, std::span<const std::uint8_t> data,
                                     std::uint32_t size) {
  if (compression == "none") {
    if (data.size() != size) {
      throw std::runtime_error("uncompressed chunk holds " + std::to_string(data.size()) +
                               " bytes, its header says " + std::to_string(size));
    }
    return {data.begin(), data.end()};
  }
  // One spare byte: a stream that decompresses to more than `size` is then detected.
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size) + 1);
  unsigned int out_size = size + 1;
  if (compression == "bz2") {
    const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_size, as_chars(data),
                                              static_cast<unsigned int>(data.size()), 0, 0);
    if (rc != BZ_OK) throw std::runtime_error("corrupt bz2 chunk (libbz2 error " + std::to_string(rc) + ")");
  } else if (compression == "lz4") {
    const int rc = roslz4_buffToBuffDecompress(as_chars(data), static_cast<unsigned int>(data.size()),
                                               reinterpret_cast<char*>(out.data()), &out_size);
    if (rc != ROSLZ4_OK) throw std::runtime_error("corrupt lz4 chunk (roslz4 error " + std::to_string(rc) + ")");
  } else {
    throw std::runtime_error("unsupported chunk compression '" + std::string(compression) +
                             "' (supported: none, bz2, lz4)");
  }
  if (out_size != size) {
    throw std::runtime_error(std::string(compression) + " chunk decompresses to " + std::to_string(out_size) +
                             " bytes, its header says " + std::to_string(size));
  }
  out.resize(size);
  return out;
}

std::vector<std::uint8_t> compress(std::string_view compression, std::span<const std::uint8_t> data) {
  if (compression == "none") return {data.begin(), data.end()};
  const auto n = static_cast<unsigned int>(data.size());
  if (compression == "bz2") {
    // libbz2's documented bound: 1% larger plus 600 bytes.
    unsigned int out_size = n + n / 100 + 601;
    std::vector<std::uint8_t> out(out_size);
    const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &out_size, as_chars(data), n,
                                            9, 0, 30);
    if (rc != BZ_OK) throw std::runtime_error("bz2 compression failed (libbz2 error " + std::to_string(rc) + ")");
    out.resize(out_size);
    return out;
  }
  if (compression == "lz4") {
    // LZ4's block bound plus the frame: header, a 4-byte size per block (block_size_id 6 = 1 MiB),
    // end mark and checksum.
    unsigned int out_size = static_cast<unsigned int>(LZ4_compressBound(static_cast<int>(n))) + 64 + 4 * (n / (1u << 20) + 1);
    std::vector<std::uint8_t> out(out_size);
    const int rc = roslz4_buffToBuffCompress(as_chars(data), n, reinterpret_cast<char*>(out.data()), &out_size, 6);
    if (rc != ROSLZ4_OK) throw std::runtime_error("lz4 compression failed (roslz4 error " + std::to_string(rc) + ")");
    out.resize(out_size);
    return out;
  }
  throw std::invalid_argument("unsupported chunk compression '" + std::string(compression) + "'");
}

}  // namespace liotrack::rosbag_detail
