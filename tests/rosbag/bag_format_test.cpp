// The bag container: writer/reader round trips for every compression, truncation at many byte
// offsets against a brute-force count of the complete records, corrupt and foreign files.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <tuple>

#include "liotrack/core/errors.hpp"
#include "liotrack/rosbag/bag_reader.hpp"
#include "liotrack/rosbag/bag_writer.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

std::string compression_name(const ::testing::TestParamInfo<BagCompression>& p) {
  return p.param == BagCompression::Bz2 ? "bz2" : p.param == BagCompression::Lz4 ? "lz4" : "none";
}

struct Written {
  std::uint32_t connection;
  std::int64_t time_ns;
  std::vector<std::uint8_t> payload;
};

std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

void write_bytes(const std::filesystem::path& p, const std::vector<std::uint8_t>& b, std::size_t n) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

// 3 topics, 300 messages of 1..600 bytes, times mostly increasing with some going back.
std::vector<Written> write_sample(const std::filesystem::path& path, BagCompression compression) {
  BagWriterConfig cfg;
  cfg.compression = compression;
  cfg.chunk_size = 4096;
  BagWriter w(path, cfg);
  const std::uint32_t a = w.add_connection("/a", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", "string data");
  const std::uint32_t b = w.add_connection("/b", "pkg/B", "0123456789abcdef0123456789abcdef", "uint8[] x", true);
  const std::uint32_t c = w.add_connection("/c", "pkg/C", "fedcba9876543210fedcba9876543210", "int32 y");
  std::mt19937 rng(7);
  std::vector<Written> out;
  for (int i = 0; i < 300; ++i) {
    Written m;
    m.connection = std::array<std::uint32_t, 3>{a, b, c}[static_cast<std::size_t>(i % 3)];
    m.time_ns = 1'600'000'000'000'000'000LL + 1'000'000LL * i - (i % 17 == 0 ? 5'000'000LL : 0);
    m.payload.resize(1 + rng() % 600);
    for (auto& x : m.payload) x = static_cast<std::uint8_t>(rng());
    w.write(m.connection, m.time_ns, m.payload);
    out.push_back(std::move(m));
  }
  w.close();
  return out;
}

class BagRoundTrip : public ::testing::TestWithParam<BagCompression> {};

TEST_P(BagRoundTrip, EveryMessageReadsBackWithItsTimeAndConnection) {
  const auto path = testing::temp_dir() / "sample.bag";
  const auto written = write_sample(path, GetParam());
  std::vector<std::string> warnings;
  const BagReader r(path, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(r.indexed());
  ASSERT_EQ(r.connections().size(), 3u);
  EXPECT_EQ(r.connections()[1].topic, "/b");
  EXPECT_EQ(r.connections()[1].type, "pkg/B");
  EXPECT_EQ(r.connections()[1].md5sum, "0123456789abcdef0123456789abcdef");
  EXPECT_EQ(r.connections()[1].message_definition, "uint8[] x");
  EXPECT_TRUE(r.connections()[1].latching);
  EXPECT_FALSE(r.connections()[0].latching);
  EXPECT_GT(r.chunks().size(), 10u);  // 4 KiB chunks
  const char* name = GetParam() == BagCompression::Bz2 ? "bz2" : GetParam() == BagCompression::Lz4 ? "lz4" : "none";
  for (const auto& c : r.chunks()) EXPECT_EQ(c.compression, name);
  ASSERT_EQ(r.index().size(), written.size());
  // Sorted by time; every written message found exactly once (brute force on the multiset).
  std::multimap<std::tuple<std::uint32_t, std::int64_t>, std::vector<std::uint8_t>> expect;
  for (const auto& m : written) expect.emplace(std::tuple{m.connection, m.time_ns}, m.payload);
  for (std::size_t i = 0; i < r.index().size(); ++i) {
    const auto& e = r.index()[i];
    if (i > 0) {
      EXPECT_LE(r.index()[i - 1].time_ns, e.time_ns);
    }
    const auto data = r.read(e);
    const auto [lo, hi] = expect.equal_range({r.connections()[e.connection].id, e.time_ns});
    auto it = lo;
    while (it != hi && it->second != data) ++it;
    ASSERT_NE(it, hi) << "message " << i << " not among the written ones";
    expect.erase(it);
    EXPECT_EQ(r.read_prefix(e, 5), std::vector<std::uint8_t>(data.begin(), data.begin() + std::min<std::size_t>(5, data.size())));
  }
  EXPECT_TRUE(expect.empty());
  EXPECT_EQ(r.entries_of(r.connections_of("/c")).size(), 100u);
}

INSTANTIATE_TEST_SUITE_P(Compression, BagRoundTrip,
                         ::testing::Values(BagCompression::None, BagCompression::Bz2, BagCompression::Lz4),
                         compression_name);

// For each cut, the reader keeps exactly the messages a brute force finds complete: in an
// uncompressed bag every message record that ends before the cut, in a compressed one every
// message of a chunk record that ends before the cut.
class BagTruncation : public ::testing::TestWithParam<BagCompression> {};

TEST_P(BagTruncation, KeepsExactlyTheCompleteMessages) {
  const auto dir = testing::temp_dir();
  const auto full_path = dir / "full.bag";
  write_sample(full_path, GetParam());
  const auto bytes = read_file(full_path);
  const BagReader full(full_path);
  const bool compressed = GetParam() != BagCompression::None;
  std::vector<std::uint64_t> end_of;  // file offset where each index entry's data becomes complete
  for (const auto& e : full.index()) {
    const BagChunk& c = full.chunks()[e.chunk];
    if (compressed) {
      end_of.push_back(c.data_pos + c.data_size);
      continue;
    }
    const std::uint64_t at = c.data_pos + e.offset;
    std::uint32_t hl, dl;
    std::memcpy(&hl, bytes.data() + at, 4);
    std::memcpy(&dl, bytes.data() + at + 4 + hl, 4);
    end_of.push_back(at + 8 + hl + dl);
  }
  const auto cut_path = dir / "cut.bag";
  int checked = 0;
  for (std::size_t cut = 0; cut < bytes.size(); cut += 251) {
    write_bytes(cut_path, bytes, cut);
    if (cut < 13 + 4096) {
      EXPECT_THROW(BagReader r(cut_path), InputError) << "cut " << cut;
      continue;
    }
    std::vector<std::string> warnings;
    const BagReader r(cut_path, [&](const std::string& w) { warnings.push_back(w); });
    const auto expected = static_cast<std::size_t>(std::count_if(end_of.begin(), end_of.end(), [&](std::uint64_t e) { return e <= cut; }));
    ASSERT_EQ(r.index().size(), expected) << "cut at byte " << cut;
    EXPECT_FALSE(warnings.empty()) << "cut at byte " << cut;
    for (const auto& e : r.index()) EXPECT_NO_THROW((void)r.read(e));
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

INSTANTIATE_TEST_SUITE_P(Compression, BagTruncation, ::testing::Values(BagCompression::None, BagCompression::Lz4),
                         compression_name);

TEST(BagReader, UnindexedBagIsIndexedFromItsChunksWithAWarning) {
  const auto dir = testing::temp_dir();
  const auto path = dir / "full.bag";
  const auto written = write_sample(path, BagCompression::Bz2);
  auto bytes = read_file(path);
  // Drop the index section (connections + chunk infos) and set index_pos to 0, as an
  // unfinished recording leaves it; the connections are then only inside the chunks.
  const BagReader full(path);
  const auto& last = full.chunks().back();
  std::uint64_t end = last.data_pos + last.data_size;
  // Keep the index data records of the last chunk: they are followed by the connection records.
  while (end < bytes.size()) {
    std::uint32_t hl, dl;
    std::memcpy(&hl, bytes.data() + end, 4);
    const std::string header(reinterpret_cast<const char*>(bytes.data() + end + 4), hl);
    if (header.find(std::string("op=\x07", 4)) != std::string::npos) break;
    std::memcpy(&dl, bytes.data() + end + 4 + hl, 4);
    end += 8 + hl + dl;
  }
  const auto pos = std::string(reinterpret_cast<const char*>(bytes.data()), 4096).find("index_pos=");
  ASSERT_NE(pos, std::string::npos);
  std::memset(bytes.data() + pos + 10, 0, 8);
  const auto cut_path = dir / "unindexed.bag";
  write_bytes(cut_path, bytes, end);
  std::vector<std::string> warnings;
  const BagReader r(cut_path, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_FALSE(r.indexed());
  EXPECT_EQ(r.index().size(), written.size());
  EXPECT_EQ(r.connections().size(), 3u);
  for (const auto& e : r.index()) EXPECT_NO_THROW((void)r.read(e));
}

TEST(BagReader, ForeignAndEmptyFilesAreClearErrors) {
  const auto dir = testing::temp_dir();
  const auto expect_error = [](const std::filesystem::path& p, const std::string& part) {
    try {
      const BagReader r(p);
      ADD_FAILURE() << p << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), p.string());
      EXPECT_NE(e.reason().find(part), std::string::npos) << e.what();
    }
  };
  expect_error(dir / "missing.bag", "cannot open");
  expect_error(testing::write_file(dir / "empty.bag", ""), "not a ROS bag");
  expect_error(testing::write_file(dir / "text.bag", "hello world, not a bag\n"), "not a ROS bag");
  expect_error(testing::write_file(dir / "old.bag", "#ROSBAG V1.2\nxxxxxxxxxxxx"), "unsupported bag version");
  // A plausible magic followed by a record whose header length is absurd.
  std::string corrupt = "#ROSBAG V2.0\n";
  corrupt += std::string("\xff\xff\xff\x7f", 4) + std::string(64, 'x');
  expect_error(testing::write_file(dir / "corrupt.bag", corrupt), "corrupt bag");
}

TEST(BagReader, CorruptCompressedChunkNamesTheTopic) {
  const auto dir = testing::temp_dir();
  const auto path = dir / "lz4.bag";
  write_sample(path, BagCompression::Lz4);
  auto bytes = read_file(path);
  const BagReader full(path);
  const BagChunk c = full.chunks()[2];
  for (std::uint32_t k = 16; k < c.data_size; ++k) bytes[c.data_pos + k] = static_cast<std::uint8_t>(k * 31);
  const auto bad = dir / "bad.bag";
  write_bytes(bad, bytes, bytes.size());
  const BagReader r(bad);
  bool thrown = false;
  for (const auto& e : r.index()) {
    if (e.chunk != 2) continue;
    try {
      (void)r.read(e);
    } catch (const InputError& ex) {
      thrown = true;
      EXPECT_NE(ex.reason().find("topic /"), std::string::npos) << ex.what();
      EXPECT_NE(ex.reason().find("chunk 2"), std::string::npos) << ex.what();
    }
    break;
  }
  EXPECT_TRUE(thrown);
}

// Random byte corruption anywhere: opening and reading every message either works or throws
// InputError; nothing else escapes (a crash or another exception fails the test).
TEST(BagReader, RandomCorruptionNeverEscapesAsAnythingButInputError) {
  const auto dir = testing::temp_dir();
  const auto path = dir / "sample.bag";
  write_sample(path, BagCompression::None);
  const auto clean = read_file(path);
  std::mt19937 rng(11);
  const auto bad = dir / "bad.bag";
  int errors = 0;
  for (int trial = 0; trial < 150; ++trial) {
    auto bytes = clean;
    for (int k = 0; k < 4; ++k) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
    write_bytes(bad, bytes, bytes.size());
    try {
      const BagReader r(bad);
      for (const auto& e : r.index()) (void)r.read(e);
    } catch (const InputError&) {
      ++errors;
    }
  }
  SUCCEED() << errors << " of 150 corrupted bags were rejected";
}

TEST(BagWriter, RejectsBadArguments) {
  const auto path = testing::temp_dir() / "w.bag";
  BagWriter w(path);
  const auto c = w.add_connection("/x", "sensor_msgs/Imu");
  EXPECT_THROW(w.write(c + 1, 0, {}), std::invalid_argument);
  EXPECT_THROW(w.write(c, -1, {}), std::invalid_argument);
  EXPECT_THROW(w.add_connection("/y", "unknown_msgs/Thing"), std::invalid_argument);
  EXPECT_THROW(w.add_connection("", "sensor_msgs/Imu"), std::invalid_argument);
  w.close();
  EXPECT_THROW(w.write(c, 0, {}), std::logic_error);
  BagWriterConfig bad;
  bad.chunk_size = 10;
  EXPECT_THROW(bad.validate(), ConfigError);
  EXPECT_EQ(to_ros_ns(1.5), 1'500'000'000);
  EXPECT_THROW(to_ros_ns(-1.0), std::invalid_argument);
  EXPECT_THROW(to_ros_ns(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
