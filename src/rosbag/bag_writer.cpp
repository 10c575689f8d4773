#include "liotrack/rosbag/bag_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "compression.hpp"
#include "liotrack/core/errors.hpp"
#include "message_definitions.hpp"
#include "records.hpp"

namespace liotrack {

using namespace rosbag_detail;

void BagWriterConfig::validate() const {
  require(chunk_size >= 1024 && chunk_size <= (1u << 30), "chunk_size", "must be in [1 KiB, 1 GiB]");
}

std::int64_t to_ros_ns(double t) {
  if (!std::isfinite(t) || t < 0.0 || t >= 4294967296.0) {
    throw std::invalid_argument("time " + std::to_string(t) + " s is not a valid ROS time (0 <= t < 2^32 s)");
  }
  return std::llround(t * 1e9);
}

namespace {

const char* compression_name(BagCompression c) {
  switch (c) {
    case BagCompression::Bz2: return "bz2";
    case BagCompression::Lz4: return "lz4";
    default: return "none";
  }
}

struct Connection {
  std::string topic, type, md5sum, definition;
  bool latching = false;
  bool written = false;  // its record is in a chunk already
};

struct ChunkInfo {
  std::uint64_t pos = 0;
  std::int64_t start = 0, end = 0;
  std::map<std::uint32_t, std::uint32_t> counts;
};

// A record: header_len | header | data_len | data.
void append_record(std::vector<std::uint8_t>& out, HeaderBuilder& header, std::span<const std::uint8_t> data) {
  ByteWriter w;
  w.u32(static_cast<std::uint32_t>(header.bytes().size()));
  w.bytes(header.bytes().data(), header.bytes().size());
  w.u32(static_cast<std::uint32_t>(data.size()));
  out.insert(out.end(), w.buffer().begin(), w.buffer().end());
  out.insert(out.end(), data.begin(), data.end());
}

std::vector<std::uint8_t> connection_record(std::uint32_t id, const Connection& c) {
  HeaderBuilder fields;
  fields.add_string("topic", c.topic).add_string("type", c.type).add_string("md5sum", c.md5sum);
  fields.add_string("message_definition", c.definition);
  if (c.latching) fields.add_string("latching", "1");
  HeaderBuilder header;
  header.add<std::uint8_t>("op", kOpConnection).add<std::uint32_t>("conn", id).add_string("topic", c.topic);
  std::vector<std::uint8_t> out;
  append_record(out, header, fields.bytes());
  return out;
}

}  // namespace

struct BagWriter::Impl {
  std::filesystem::path path;
  std::string path_str;
  BagWriterConfig config;
  std::FILE* f = nullptr;
  bool closed = false;
  std::vector<Connection> connections;
  std::vector<ChunkInfo> chunk_infos;
  std::size_t messages = 0;

  // The open chunk.
  std::vector<std::uint8_t> chunk;
  std::map<std::uint32_t, std::vector<std::pair<std::int64_t, std::uint32_t>>> chunk_index;
  std::int64_t chunk_start = 0, chunk_end = 0;

  void put(const void* data, std::size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, f) != n) {
      throw InputError(path_str, std::string("write error: ") + std::strerror(errno));
    }
  }
  void put(const std::vector<std::uint8_t>& b) { put(b.data(), b.size()); }
  std::uint64_t tell() const { return static_cast<std::uint64_t>(::ftello(f)); }

  void write_bag_header(std::uint64_t index_pos) {
    HeaderBuilder header;
    header.add<std::uint8_t>("op", kOpBagHeader)
        .add<std::uint64_t>("index_pos", index_pos)
        .add<std::uint32_t>("conn_count", static_cast<std::uint32_t>(std::count_if(
                                              connections.begin(), connections.end(),
                                              [](const Connection& c) { return c.written; })))
        .add<std::uint32_t>("chunk_count", static_cast<std::uint32_t>(chunk_infos.size()));
    // Padded with spaces so that the record fills 4096 bytes and can be rewritten in place.
    const std::size_t pad = kBagHeaderRecordSize - 8 - header.bytes().size();
    const std::vector<std::uint8_t> padding(pad, ' ');
    std::vector<std::uint8_t> rec;
    append_record(rec, header, padding);
    put(rec);
  }

  void flush_chunk() {
    if (chunk.empty()) return;
    ChunkInfo info;
    info.pos = tell();
    info.start = chunk_start;
    info.end = chunk_end;
    const char* comp = compression_name(config.compression);
    const auto data = compress(comp, chunk);
    HeaderBuilder header;
    header.add<std::uint8_t>("op", kOpChunk).add_string("compression", comp)
        .add<std::uint32_t>("size", static_cast<std::uint32_t>(chunk.size()));
    std::vector<std::uint8_t> rec;
    append_record(rec, header, data);
    for (const auto& [conn, entries] : chunk_index) {
      ByteWriter w;
      for (const auto& [t, offset] : entries) {
        w.time_ns(t);
        w.u32(offset);
      }
      HeaderBuilder ih;
      ih.add<std::uint8_t>("op", kOpIndexData).add<std::uint32_t>("ver", 1).add<std::uint32_t>("conn", conn)
          .add<std::uint32_t>("count", static_cast<std::uint32_t>(entries.size()));
      append_record(rec, ih, w.buffer());
      info.counts[conn] = static_cast<std::uint32_t>(entries.size());
    }
    put(rec);
    chunk_infos.push_back(std::move(info));
    chunk.clear();
    chunk_index.clear();
  }
};

BagWriter::BagWriter(const std::filesystem::path& path, const BagWriterConfig& config)
    : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->path = path;
  impl_->path_str = path.string();
  impl_->config = config;
  impl_->f = std::fopen(impl_->path_str.c_str(), "wb");
  if (!impl_->f) throw InputError(impl_->path_str, std::string("cannot create: ") + std::strerror(errno));
  impl_->put(kMagic.data(), kMagic.size());
  impl_->write_bag_header(0);
}

BagWriter::~BagWriter() {
  if (!impl_) return;
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): documented, call close() to see errors
  }
  if (impl_->f) std::fclose(impl_->f);
}

std::uint32_t BagWriter::add_connection(const std::string& topic, const std::string& type,
                                        const std::string& md5sum, const std::string& message_definition,
                                        bool latching) {
  if (impl_->closed) throw std::logic_error("BagWriter: add_connection() after close()");
  if (topic.empty()) throw std::invalid_argument("BagWriter: empty topic name");
  impl_->connections.push_back({topic, type, md5sum, message_definition, latching, false});
  return static_cast<std::uint32_t>(impl_->connections.size() - 1);
}

std::uint32_t BagWriter::add_connection(const std::string& topic, const std::string& type, bool latching) {
  const auto& d = message_definition(type);
  return add_connection(topic, type, std::string(d.md5sum), std::string(d.definition), latching);
}

void BagWriter::write(std::uint32_t connection, std::int64_t time_ns, std::span<const std::uint8_t> message) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error("BagWriter: write() after close()");
  if (connection >= m.connections.size()) throw std::invalid_argument("BagWriter: unknown connection id");
  if (time_ns < 0) throw std::invalid_argument("BagWriter: negative record time");
  Connection& c = m.connections[connection];
  if (!c.written) {
    const auto rec = connection_record(connection, c);
    m.chunk.insert(m.chunk.end(), rec.begin(), rec.end());
    c.written = true;
  }
  if (m.chunk_index.empty()) {
    m.chunk_start = m.chunk_end = time_ns;
  }
  m.chunk_start = std::min(m.chunk_start, time_ns);
  m.chunk_end = std::max(m.chunk_end, time_ns);
  m.chunk_index[connection].emplace_back(time_ns, static_cast<std::uint32_t>(m.chunk.size()));
  HeaderBuilder header;
  header.add<std::uint8_t>("op", kOpMessage).add<std::uint32_t>("conn", connection).add_time("time", time_ns);
  append_record(m.chunk, header, message);
  ++m.messages;
  if (m.chunk.size() >= m.config.chunk_size) m.flush_chunk();
}

void BagWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.flush_chunk();
  const std::uint64_t index_pos = m.tell();
  std::vector<std::uint8_t> tail;
  for (std::uint32_t i = 0; i < m.connections.size(); ++i) {
    if (!m.connections[i].written) continue;  // a connection without messages is left out
    const auto rec = connection_record(i, m.connections[i]);
    tail.insert(tail.end(), rec.begin(), rec.end());
  }
  for (const auto& info : m.chunk_infos) {
    ByteWriter w;
    for (const auto& [conn, count] : info.counts) {
      w.u32(conn);
      w.u32(count);
    }
    HeaderBuilder h;
    h.add<std::uint8_t>("op", kOpChunkInfo).add<std::uint32_t>("ver", 1).add<std::uint64_t>("chunk_pos", info.pos)
        .add_time("start_time", info.start).add_time("end_time", info.end)
        .add<std::uint32_t>("count", static_cast<std::uint32_t>(info.counts.size()));
    append_record(tail, h, w.buffer());
  }
  m.put(tail);
  if (::fseeko(m.f, static_cast<off_t>(kMagic.size()), SEEK_SET) != 0) {
    throw InputError(m.path_str, std::string("seek error: ") + std::strerror(errno));
  }
  m.write_bag_header(index_pos);
  const int rc = std::fclose(m.f);
  m.f = nullptr;
  if (rc != 0) throw InputError(m.path_str, std::string("close error: ") + std::strerror(errno));
}

std::size_t BagWriter::message_count() const { return impl_->messages; }
const std::filesystem::path& BagWriter::path() const { return impl_->path; }

}  // namespace liotrack
