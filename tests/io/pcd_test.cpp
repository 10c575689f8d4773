// PCD (ascii, binary, binary_compressed with a hand-built LZF stream), LZF itself and PLY:
// hand-written files, bad input and writer round trips.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/lzf.hpp"
#include "liotrack/io/pcd.hpp"
#include "liotrack/io/ply.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

template <class T>
std::string le(T v) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  return s;
}

std::string bytes(std::initializer_list<int> v) {
  std::string s;
  for (int b : v) s.push_back(static_cast<char>(b));
  return s;
}

// ---- LZF ----

TEST(Lzf, LiteralRun) {
  // Control byte 4 = a literal run of 4 + 1 bytes.
  EXPECT_EQ(lzf_decompress(bytes({4}) + "hello", 5), "hello");
}

TEST(Lzf, OverlappingBackReferenceRepeatsAPattern) {
  // "abc" as a literal (control 2), then a reference of length 6 (field 6 - 2 = 4 in the top
  // three bits: 4 << 5 = 0x80) at offset 3 (stored as 3 - 1 = 2): copies "abcabc" byte by byte.
  EXPECT_EQ(lzf_decompress(bytes({2}) + "abc" + bytes({0x80, 2}), 9), "abcabcabc");
}

TEST(Lzf, LongBackReferenceUsesTheExtraLengthByte) {
  // One 'x', then length 20 = 2 + 7 + 11: top bits 7 (0xE0), extra byte 11, offset 1 (stored 0).
  EXPECT_EQ(lzf_decompress(bytes({0}) + "x" + bytes({0xE0, 11, 0}), 21), std::string(21, 'x'));
  // Offset with high bits: 300 literal-free bytes are not needed; a reference 257 back
  // ((1 << 8) + 0 + 1) into a 257-byte literal history.
  std::string lit;
  std::string stream;
  for (int run = 0; run < 9; ++run) {  // 9 literal runs of up to 32 bytes = 257 bytes
    const int n = run < 8 ? 32 : 1;
    std::string chunk;
    for (int k = 0; k < n; ++k) chunk.push_back(static_cast<char>('A' + (run * 32 + k) % 26));
    stream += bytes({n - 1}) + chunk;
    lit += chunk;
  }
  stream += bytes({(1 << 5) | 1, 0});  // length 3, offset (1 << 8) + 0 + 1 = 257
  EXPECT_EQ(lzf_decompress(stream, 260), lit + lit.substr(0, 3));
}

TEST(Lzf, CorruptStreamsAreRejected) {
  EXPECT_THROW((void)lzf_decompress(bytes({5}) + "ab", 6), std::invalid_argument);          // literal past the end
  EXPECT_THROW((void)lzf_decompress(bytes({0}) + "a" + bytes({0x20, 5}), 4), std::invalid_argument);  // before start
  EXPECT_THROW((void)lzf_decompress(bytes({0}) + "a" + bytes({0x20}), 4), std::invalid_argument);     // no offset
  EXPECT_THROW((void)lzf_decompress(bytes({4}) + "hello", 4), std::invalid_argument);      // larger than expected
  EXPECT_THROW((void)lzf_decompress(bytes({4}) + "hello", 6), std::invalid_argument);      // smaller than expected
}

// ---- PCD ----

const char* kHeader3 = "VERSION 0.7\nFIELDS x y z intensity ring\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                       "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

TEST(Pcd, BinaryCompressedFromAHandBuiltLzfStream) {
  // Two points (1, 2, 5, 0.5, 7) and (3, 4, 5, 0.25, 9). PCL's binary_compressed stores each
  // field for all points, field after field: x0 x1 y0 y1 z0 z1 i0 i1 r0 r1 (36 bytes). The
  // stream: a literal run for x and y (16 bytes), a literal run for z0, a back-reference of
  // length 4 at offset 4 for z1 (= z0), and a literal run for intensity and ring (12 bytes).
  const std::string xy = le(1.0f) + le(3.0f) + le(2.0f) + le(4.0f);
  const std::string z0 = le(5.0f);
  const std::string ir = le(0.5f) + le(0.25f) + le(std::uint16_t{7}) + le(std::uint16_t{9});
  const std::string stream = bytes({15}) + xy + bytes({3}) + z0 + bytes({(4 - 2) << 5, 4 - 1}) + bytes({11}) + ir;
  const std::string file = std::string(kHeader3) + "DATA binary_compressed\n" +
                           le(static_cast<std::uint32_t>(stream.size())) + le(std::uint32_t{36}) + stream;
  const auto f = testing::write_file(testing::temp_dir() / "c.pcd", file);
  const PointCloud c = read_pcd(f);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Vec3(1, 2, 5));
  EXPECT_EQ(c.points[1], Vec3(3, 4, 5));
  EXPECT_EQ(c.intensity[1], 0.25f);
  EXPECT_EQ(c.ring[0], 7);
  EXPECT_EQ(c.ring[1], 9);
  EXPECT_FALSE(c.has_time());

  // The same bytes with a corrupt stream, or a wrong uncompressed size.
  std::string corrupt = file;
  corrupt[corrupt.size() - ir.size() - 1] = 20;  // literal run longer than the data left
  EXPECT_THROW((void)read_pcd(testing::write_file(testing::temp_dir() / "x.pcd", corrupt)), InputError);
  std::string wrong = std::string(kHeader3) + "DATA binary_compressed\n" +
                      le(static_cast<std::uint32_t>(stream.size())) + le(std::uint32_t{40}) + stream;
  EXPECT_THROW((void)read_pcd(testing::write_file(testing::temp_dir() / "y.pcd", wrong)), InputError);
}

TEST(Pcd, BinaryWithEveryTypeAndSkippedFields) {
  // x y z as F8, an unknown I2 field with COUNT 2, intensity U1, time F4, label I4, semantic U1.
  const std::string header =
      "# comment\nVERSION .7\nFIELDS x y z pad intensity time label semantic\nSIZE 8 8 8 2 1 4 4 1\n"
      "TYPE F F F I U F I U\nCOUNT 1 1 1 2 1 1 1 1\nWIDTH 1\nHEIGHT 2\nPOINTS 2\nDATA binary\n";
  std::string data;
  for (int i = 0; i < 2; ++i) {
    data += le(0.1 + i) + le(-2.5 * i) + le(1e-3);
    data += le(std::int16_t{-7}) + le(std::int16_t{8});
    data += le(static_cast<std::uint8_t>(200 + i)) + le(-0.05f * i) + le(std::int32_t{-3 + i}) +
            le(static_cast<std::uint8_t>(6));
  }
  const auto dir = testing::temp_dir();
  const PointCloud c = read_pcd(testing::write_file(dir / "b.pcd", header + data));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Vec3(1.1, -2.5, 1e-3));  // F8 values exactly
  EXPECT_EQ(c.intensity[0], 200.0f);
  EXPECT_EQ(c.time[1], -0.05f);
  EXPECT_EQ(c.label[0], -3);
  EXPECT_EQ(c.semantic[1], Semantic::Vehicle);
  EXPECT_FALSE(c.has_ring());
  const PcdHeader h = read_pcd_header(dir / "b.pcd");
  EXPECT_EQ(h.width, 1u);
  EXPECT_EQ(h.height, 2u);
  EXPECT_EQ(h.fields[3].count, 2);
  // Truncated: the last byte missing.
  const auto t = testing::write_file(dir / "t.pcd", header + data.substr(0, data.size() - 1));
  try {
    (void)read_pcd(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("truncated"), std::string::npos) << e.what();
  }
}

TEST(Pcd, AsciiOrganisedCloudKeepsOrDropsNaN) {
  const std::string text =
      "VERSION 0.7\nFIELDS x y z normal intensity\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 3 1\n"
      "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
      "1 2 3 0 0 1 0.5\nnan nan nan 0 0 1 0\n4 5 6 0 1 0 0.25\n7 8 9 1 0 0 1\n";
  const auto f = testing::write_file(testing::temp_dir() / "a.pcd", text);
  std::vector<std::string> warnings;
  const PointCloud dropped = read_pcd(f, {}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(dropped.size(), 3u);
  EXPECT_EQ(dropped.points[1], Vec3(4, 5, 6));
  EXPECT_EQ(dropped.intensity[1], 0.25f);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("dropped 1 of 4"), std::string::npos);
  PcdReadOptions keep;
  keep.drop_non_finite = false;
  const PointCloud kept = read_pcd(f, keep);
  ASSERT_EQ(kept.size(), 4u);  // the 2 x 2 layout stays
  EXPECT_TRUE(std::isnan(kept.points[1].x()));
  EXPECT_EQ(kept.points[3], Vec3(7, 8, 9));
}

void expect_pcd_error(const std::string& text, const std::string& what, std::size_t line = 0) {
  const auto f = testing::write_file(testing::temp_dir() / "e.pcd", text);
  try {
    (void)read_pcd(f);
    FAIL() << what;
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.line(), line) << e.what();
    }
  }
}

TEST(Pcd, BadInput) {
  const std::string h = "VERSION 0.7\nFIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\nWIDTH 2\nPOINTS 2\nDATA ascii\n";
  expect_pcd_error(h + "1 2 3 4\n", "truncated");
  expect_pcd_error(h + "1 2 3 4\n1 2 3\n", "expected 4 values, found 3", 9);
  expect_pcd_error(h + "1 2 3 4\n1 two 3 4\n", "field 'y'", 9);
  expect_pcd_error(h + "1 2 3 4\n1 2 3 4.5\n", "ring value");
  expect_pcd_error(h + "1 2 3 4\n1 2 3 4\n1 2 3 4\n", "more point lines");
  expect_pcd_error("VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", "no x, y and z");
  expect_pcd_error("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "unsupported SIZE");
  expect_pcd_error("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 2\nDATA ascii\n", "POINTS");
  expect_pcd_error("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", "no DATA line");
  expect_pcd_error("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "different numbers");
  expect_pcd_error("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA lzma\n", "field 'DATA'", 6);
  EXPECT_THROW((void)read_pcd(testing::temp_dir() / "none.pcd"), InputError);
}

PointCloud full_cloud(std::size_t n) {
  PointCloud c;
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(testing::rng()), u(testing::rng()), u(testing::rng()) / 10);
    c.intensity.push_back(static_cast<float>(i) / static_cast<float>(n));
    c.time.push_back(static_cast<float>(i) * 1e-6f - 0.05f);
    c.ring.push_back(static_cast<std::uint16_t>(i % 64));
    c.label.push_back(static_cast<std::int32_t>(i % 7) - 1);
    c.semantic.push_back(static_cast<Semantic>(i % 13));
  }
  return c;
}

void expect_same(const PointCloud& a, const PointCloud& b, bool exact_xyz) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.has_intensity(), b.has_intensity());
  EXPECT_EQ(a.has_time(), b.has_time());
  EXPECT_EQ(a.has_ring(), b.has_ring());
  EXPECT_EQ(a.has_label(), b.has_label());
  EXPECT_EQ(a.has_semantic(), b.has_semantic());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double want = exact_xyz ? a.points[i][k] : static_cast<double>(static_cast<float>(a.points[i][k]));
      ASSERT_EQ(b.points[i][k], want) << i;
    }
  }
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.semantic, b.semantic);
}

TEST(Pcd, WriteReadRoundTrip) {
  const auto dir = testing::temp_dir();
  const PointCloud c = full_cloud(500);
  write_pcd(dir / "f.pcd", c);
  expect_same(c, read_pcd(dir / "f.pcd"), false);
  PcdWriteOptions d;
  d.double_xyz = true;
  write_pcd(dir / "d.pcd", c, d);
  expect_same(c, read_pcd(dir / "d.pcd"), true);
  PointCloud xyz;
  xyz.points = c.points;
  write_pcd(dir / "x.pcd", xyz);
  expect_same(xyz, read_pcd(dir / "x.pcd"), false);
  EXPECT_EQ(read_pcd_header(dir / "f.pcd").fields.size(), 8u);
  EXPECT_EQ(read_pcd_header(dir / "x.pcd").fields.size(), 3u);
}

// ---- PLY ----

TEST(Ply, WriteReadRoundTrip) {
  const auto dir = testing::temp_dir();
  const PointCloud c = full_cloud(300);
  write_ply(dir / "f.ply", c);
  expect_same(c, read_ply(dir / "f.ply"), false);
  PlyWriteOptions d;
  d.double_xyz = true;
  write_ply(dir / "d.ply", c, d);
  expect_same(c, read_ply(dir / "d.ply"), true);
}

TEST(Ply, AsciiWithASkippedElementBeforeTheVertices) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment hand-written\nelement camera 2\nproperty float a\nproperty list uchar int ids\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "property ushort ring\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0.5 3 1 2 3\n1.5 0\n1 2 3 255 4\n-1 -2 -3 0 5\n3 0 1 1\n";
  const PointCloud c = read_ply(testing::write_file(testing::temp_dir() / "a.ply", text));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Vec3(-1, -2, -3));
  EXPECT_EQ(c.ring[0], 4);
  EXPECT_FALSE(c.has_intensity());
}

TEST(Ply, BigEndianBinary) {
  std::string be;
  for (float v : {1.5f, -2.0f, 0.25f}) {
    std::string b = le(v);
    be += std::string(b.rbegin(), b.rend());
  }
  const std::string text = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nend_header\n" + be;
  const PointCloud c = read_ply(testing::write_file(testing::temp_dir() / "b.ply", text));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Vec3(1.5, -2.0, 0.25));
}

TEST(Ply, BadInput) {
  const auto dir = testing::temp_dir();
  const std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n";
  EXPECT_THROW((void)read_ply(testing::write_file(dir / "t.ply", h + le(1.0f) + le(2.0f) + le(3.0f) + le(4.0f))),
               InputError);  // truncated
  EXPECT_THROW((void)read_ply(testing::write_file(dir / "n.ply", "plx\n")), InputError);
  EXPECT_THROW((void)read_ply(testing::write_file(dir / "h.ply", "ply\nformat ascii 1.0\nelement vertex 1\n")),
               InputError);  // no end_header
  EXPECT_THROW((void)read_ply(testing::write_file(dir / "z.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                                 "property float x\nend_header\n1\n")),
               InputError);  // no y, z
  EXPECT_THROW((void)read_ply(dir / "none.ply"), InputError);
}

}  // namespace
}  // namespace liotrack
