#include "liotrack/rosbag/bag_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "compression.hpp"
#include "liotrack/core/errors.hpp"
#include "records.hpp"

namespace liotrack {

using namespace rosbag_detail;

namespace {

constexpr std::uint32_t kMaxHeaderLen = 1u << 24;  // no real record header comes near 16 MiB

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads up to n bytes at `offset`; returns how many were read (fewer only at the end of file).
std::size_t pread_some(int fd, void* buf, std::size_t n, std::uint64_t offset) {
  std::size_t done = 0;
  auto* b = static_cast<char*>(buf);
  while (done < n) {
    const ssize_t r = ::pread(fd, b + done, n - done, static_cast<off_t>(offset + done));
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("read error: ") + std::strerror(errno));
    }
    if (r == 0) break;
    done += static_cast<std::size_t>(r);
  }
  return done;
}

BagConnection parse_connection(const std::vector<HeaderField>& header, std::span<const std::uint8_t> data) {
  BagConnection c;
  c.id = field_as<std::uint32_t>(header, "conn");
  c.topic = field_string(header, "topic");
  const auto fields = parse_header(data);
  if (c.topic.empty()) c.topic = field_string(fields, "topic");
  c.type = field_string(fields, "type");
  c.md5sum = field_string(fields, "md5sum");
  c.message_definition = field_string(fields, "message_definition");
  c.callerid = field_string(fields, "callerid");
  c.latching = field_string(fields, "latching") == "1";
  return c;
}

}  // namespace

struct BagReader::Impl {
  std::filesystem::path path;
  std::string path_str;
  WarningSink warnings;
  Fd file;
  std::uint64_t size = 0;
  std::vector<BagConnection> connections;
  std::map<std::uint32_t, std::uint32_t> connection_slot;  // bag id -> position in `connections`
  std::vector<BagChunk> chunks;
  std::vector<BagIndexEntry> index;                         // connection = bag id until finish()
  bool indexed = false;

  mutable std::mutex cache_mutex;
  mutable std::uint32_t cached_chunk = UINT32_MAX;
  mutable std::shared_ptr<const std::vector<std::uint8_t>> cached;

  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const {
    throw InputError(path_str, "byte " + std::to_string(offset) + ": " + what);
  }

  std::vector<std::uint8_t> read_at(std::uint64_t offset, std::size_t n) const {
    std::vector<std::uint8_t> buf(n);
    const std::size_t got = pread_some(file.fd, buf.data(), n, offset);
    buf.resize(got);
    return buf;
  }

  void add_connection(BagConnection c) {
    if (connection_slot.count(c.id)) return;
    connection_slot[c.id] = static_cast<std::uint32_t>(connections.size());
    connections.push_back(std::move(c));
  }

  // Records inside an (uncompressed) chunk buffer: connections and messages. Stops at the first
  // incomplete record when `partial` (the recovered part of a truncated chunk).
  std::size_t scan_chunk_records(std::uint32_t chunk, std::span<const std::uint8_t> data, bool partial,
                                 bool add_messages) {
    std::size_t messages = 0;
    ByteReader r(data);
    while (r.left() > 0) {
      const std::size_t start = r.pos();
      try {
        const std::uint32_t hl = r.u32("record header length");
        const auto header = parse_header(r.bytes(hl, "record header"));
        const std::uint32_t dl = r.u32("record data length");
        const auto body = r.bytes(dl, "record data");
        const auto op = field_as<std::uint8_t>(header, "op");
        if (op == kOpConnection) {
          add_connection(parse_connection(header, body));
        } else if (op == kOpMessage && add_messages) {
          index.push_back({field_as<std::uint32_t>(header, "conn"), field_time(header, "time"), chunk,
                           static_cast<std::uint32_t>(start)});
          ++messages;
        }
      } catch (const std::exception& e) {
        if (partial) break;
        fail(chunks[chunk].data_pos, "chunk " + std::to_string(chunk) + ", record at chunk offset " +
                                         std::to_string(start) + ": " + e.what() + " (corrupt chunk)");
      }
    }
    return messages;
  }

  std::shared_ptr<const std::vector<std::uint8_t>> chunk_data(std::uint32_t i) const {
    std::lock_guard lock(cache_mutex);
    if (cached_chunk == i) return cached;
    const BagChunk& c = chunks[i];
    auto raw = read_at(c.data_pos, c.data_size);
    if (raw.size() != c.data_size) fail(c.data_pos, "chunk " + std::to_string(i) + " is cut short");
    std::shared_ptr<const std::vector<std::uint8_t>> out;
    if (!c.complete) {
      out = std::make_shared<const std::vector<std::uint8_t>>(std::move(raw));
    } else {
      try {
        out = std::make_shared<const std::vector<std::uint8_t>>(decompress(c.compression, raw, c.size));
      } catch (const std::exception& e) {
        fail(c.data_pos, "chunk " + std::to_string(i) + ": " + e.what());
      }
    }
    cached_chunk = i;
    cached = out;
    return out;
  }

  void scan();
  void finish();
};

void BagReader::Impl::scan() {
  path_str = path.string();
  file.fd = ::open(path_str.c_str(), O_RDONLY | O_CLOEXEC);
  if (file.fd < 0) throw InputError(path_str, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(path_str, "not a regular file");
  size = static_cast<std::uint64_t>(st.st_size);

  const auto magic = read_at(0, kMagic.size());
  if (std::string_view(reinterpret_cast<const char*>(magic.data()), magic.size()) != kMagic) {
    if (magic.size() >= 9 && std::memcmp(magic.data(), "#ROSBAG V", 9) == 0) {
      throw InputError(path_str, "unsupported bag version (only ROS bag format 2.0 is read)");
    }
    throw InputError(path_str, "not a ROS bag: no '#ROSBAG V2.0' magic");
  }

  std::uint64_t pos = kMagic.size();
  std::uint64_t index_pos = 0;
  std::uint32_t conn_count = 0, chunk_count = 0;
  std::size_t index_connections = 0, index_chunk_infos = 0;
  bool first = true;
  std::size_t skipped_top_messages = 0;
  std::set<int> unknown_ops;
  std::vector<bool> chunk_indexed;
  while (pos < size) {
    const std::uint64_t rec = pos;
    std::uint8_t len4[4];
    if (pread_some(file.fd, len4, 4, pos) < 4) {
      warn(warnings, path_str + ": the bag ends mid-record at byte " + std::to_string(rec) + " of " +
                         std::to_string(size) + " (truncated); the incomplete record is skipped");
      break;
    }
    std::uint32_t hl;
    std::memcpy(&hl, len4, 4);
    if (hl > kMaxHeaderLen) fail(rec, "record header length " + std::to_string(hl) + " is implausible (corrupt bag)");
    if (rec + 8 + hl > size) {
      if (first) fail(rec, "the bag header record is cut short (truncated bag)");
      warn(warnings, path_str + ": the bag ends mid-record at byte " + std::to_string(rec) + " of " +
                         std::to_string(size) + " (truncated); the incomplete record is skipped");
      break;
    }
    const auto header_bytes = read_at(rec + 4, hl);
    std::vector<HeaderField> header;
    std::uint8_t op = 0;
    try {
      header = parse_header(header_bytes);
      op = field_as<std::uint8_t>(header, "op");
    } catch (const std::exception& e) {
      fail(rec, std::string("record header: ") + e.what() + " (corrupt bag)");
    }
    std::uint32_t dl;
    std::memcpy(&dl, read_at(rec + 4 + hl, 4).data(), 4);
    const std::uint64_t data_pos = rec + 8 + hl;
    const bool cut = data_pos + dl > size;
    if (first && op != kOpBagHeader) fail(rec, "the first record is not the bag header (corrupt bag)");
    if (first && cut) fail(rec, "the bag header record is cut short (truncated bag)");
    try {
      if (op == kOpBagHeader) {
        index_pos = field_as<std::uint64_t>(header, "index_pos");
        conn_count = field_as<std::uint32_t>(header, "conn_count");
        chunk_count = field_as<std::uint32_t>(header, "chunk_count");
      } else if (op == kOpChunk) {
        BagChunk c;
        c.data_pos = data_pos;
        c.data_size = dl;
        c.size = field_as<std::uint32_t>(header, "size");
        c.compression = field_string(header, "compression");
        if (c.compression != "none" && c.compression != "bz2" && c.compression != "lz4") {
          fail(rec, "chunk compression '" + c.compression + "' is not supported (none, bz2, lz4)");
        }
        const auto i = static_cast<std::uint32_t>(chunks.size());
        if (cut) {
          const std::uint64_t have = size - data_pos;
          if (c.compression == "none") {
            c.data_size = static_cast<std::uint32_t>(have);
            c.complete = false;
            chunks.push_back(c);
            chunk_indexed.push_back(true);
            const auto part = read_at(data_pos, c.data_size);
            const std::size_t n = scan_chunk_records(i, part, true, true);
            warn(warnings, path_str + ": the bag ends mid-chunk (chunk " + std::to_string(i) + " at byte " +
                               std::to_string(rec) + ", " + std::to_string(have) + " of " + std::to_string(dl) +
                               " bytes; truncated, or a corrupt chunk length): recovered " + std::to_string(n) +
                               " complete messages of that chunk");
          } else {
            warn(warnings, path_str + ": the bag ends mid-chunk (" + c.compression + " chunk " +
                               std::to_string(i) + " at byte " + std::to_string(rec) + ", " + std::to_string(have) +
                               " of " + std::to_string(dl) + " bytes; truncated, or a corrupt chunk length): the chunk is dropped");
          }
          break;
        }
        chunks.push_back(c);
        chunk_indexed.push_back(false);
      } else if (cut) {
        warn(warnings, path_str + ": the bag ends mid-record at byte " + std::to_string(rec) + " of " +
                           std::to_string(size) + " (truncated); the incomplete record is skipped");
        break;
      } else if (op == kOpIndexData) {
        if (chunks.empty()) {
          warn(warnings, path_str + ": byte " + std::to_string(rec) + ": index record before any chunk, skipped");
        } else {
          const auto ver = field_as<std::uint32_t>(header, "ver");
          if (ver != 1) fail(rec, "index record version " + std::to_string(ver) + " (expected 1)");
          const auto conn = field_as<std::uint32_t>(header, "conn");
          const auto count = field_as<std::uint32_t>(header, "count");
          if (static_cast<std::uint64_t>(count) * 12 != dl) {
            fail(rec, "index record of " + std::to_string(count) + " messages has " + std::to_string(dl) +
                          " data bytes (corrupt bag)");
          }
          const auto data = read_at(data_pos, dl);
          ByteReader r(data);
          const auto chunk = static_cast<std::uint32_t>(chunks.size() - 1);
          for (std::uint32_t k = 0; k < count; ++k) {
            const std::int64_t t = r.time_ns("index entry");
            const std::uint32_t offset = r.u32("index entry");
            if (offset >= chunks[chunk].size) fail(rec, "index entry offset past its chunk (corrupt bag)");
            index.push_back({conn, t, chunk, offset});
          }
          chunk_indexed[chunk] = true;
        }
      } else if (op == kOpConnection) {
        add_connection(parse_connection(header, read_at(data_pos, dl)));
        if (index_pos > 0 && rec >= index_pos) ++index_connections;
      } else if (op == kOpChunkInfo) {
        if (index_pos > 0 && rec >= index_pos) ++index_chunk_infos;
      } else if (op == kOpMessage) {
        ++skipped_top_messages;
      } else {
        unknown_ops.insert(op);
      }
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      fail(rec, std::string(e.what()) + " (corrupt bag)");
    }
    first = false;
    pos = data_pos + dl;
  }
  if (first) fail(pos, "no bag header record (truncated bag)");
  indexed = index_pos > 0 && index_pos < size && index_connections >= conn_count && index_chunk_infos >= chunk_count;
  bool truncated = pos < size;
  if (!truncated && !indexed) {
    if (index_pos == 0) {
      warn(warnings, path_str + ": the bag has no index (index_pos 0: an unfinished recording); indexed from its chunks");
    } else {
      truncated = true;
      warn(warnings, path_str + ": the bag ends at byte " + std::to_string(size) + " before its index is complete "
                         "(truncated); indexed from its chunks");
    }
  }
  // A cut after a complete chunk may have lost some of its index records: index it afresh.
  if (truncated && !chunks.empty() && chunks.back().complete && chunk_indexed.back()) {
    const auto last = static_cast<std::uint32_t>(chunks.size() - 1);
    std::erase_if(index, [&](const BagIndexEntry& e) { return e.chunk == last; });
    chunk_indexed.back() = false;
  }
  if (skipped_top_messages > 0) {
    warn(warnings, path_str + ": " + std::to_string(skipped_top_messages) +
                       " message records outside chunks skipped (not format 2.0)");
  }
  for (const int op : unknown_ops) {
    warn(warnings, path_str + ": records with unknown op code " + std::to_string(op) + " skipped");
  }
  // Chunks without index records: index them from their own records.
  std::size_t unindexed = 0;
  for (std::uint32_t i = 0; i < chunks.size(); ++i) {
    if (chunk_indexed[i]) continue;
    const auto data = chunk_data(i);
    scan_chunk_records(i, *data, false, true);
    ++unindexed;
  }
  if (unindexed > 0) {
    warn(warnings, path_str + ": " + std::to_string(unindexed) +
                       " chunks had no index records (unindexed bag); indexed from their messages");
  }
  // Connections used by messages but not listed at the end: read them from inside the chunks.
  std::set<std::uint32_t> missing;
  for (const auto& e : index) {
    if (!connection_slot.count(e.connection)) missing.insert(e.connection);
  }
  for (std::uint32_t i = 0; i < chunks.size() && !missing.empty(); ++i) {
    const auto data = chunk_data(i);
    scan_chunk_records(i, *data, !chunks[i].complete, false);
    std::erase_if(missing, [&](std::uint32_t id) { return connection_slot.count(id) > 0; });
  }
  finish();
  if (!missing.empty()) {
    warn(warnings, path_str + ": messages of " + std::to_string(missing.size()) +
                       " connections without a connection record skipped");
  }
}

void BagReader::Impl::finish() {
  std::erase_if(index, [&](const BagIndexEntry& e) { return !connection_slot.count(e.connection); });
  for (auto& e : index) e.connection = connection_slot.at(e.connection);
  std::sort(index.begin(), index.end(), [](const BagIndexEntry& a, const BagIndexEntry& b) {
    if (a.time_ns != b.time_ns) return a.time_ns < b.time_ns;
    if (a.chunk != b.chunk) return a.chunk < b.chunk;
    return a.offset < b.offset;
  });
}

BagReader::BagReader(const std::filesystem::path& path, const WarningSink& warnings)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->warnings = warnings;
  impl_->scan();
}

BagReader::~BagReader() = default;
BagReader::BagReader(BagReader&&) noexcept = default;
BagReader& BagReader::operator=(BagReader&&) noexcept = default;

const std::filesystem::path& BagReader::path() const { return impl_->path; }
std::uint64_t BagReader::file_size() const { return impl_->size; }
const std::vector<BagConnection>& BagReader::connections() const { return impl_->connections; }
const std::vector<BagChunk>& BagReader::chunks() const { return impl_->chunks; }
const std::vector<BagIndexEntry>& BagReader::index() const { return impl_->index; }
bool BagReader::indexed() const { return impl_->indexed; }

std::vector<std::uint32_t> BagReader::connections_of(const std::string& topic) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < impl_->connections.size(); ++i) {
    if (impl_->connections[i].topic == topic) out.push_back(i);
  }
  return out;
}

std::vector<BagIndexEntry> BagReader::entries_of(const std::vector<std::uint32_t>& connections) const {
  std::vector<bool> want(impl_->connections.size(), false);
  for (const auto c : connections) {
    if (c < want.size()) want[c] = true;
  }
  std::vector<BagIndexEntry> out;
  for (const auto& e : impl_->index) {
    if (want[e.connection]) out.push_back(e);
  }
  return out;
}

namespace {

// The data of a message record that starts at `offset` of a chunk buffer.
std::span<const std::uint8_t> message_data(std::span<const std::uint8_t> chunk, std::uint32_t offset) {
  ByteReader r(chunk.subspan(offset));
  const std::uint32_t hl = r.u32("message record header length");
  r.skip(hl, "message record header");
  const std::uint32_t dl = r.u32("message record data length");
  return r.bytes(dl, "message data");
}

}  // namespace

std::vector<std::uint8_t> BagReader::read_prefix(const BagIndexEntry& e, std::size_t max_bytes) const {
  const Impl& m = *impl_;
  const BagChunk& c = m.chunks.at(e.chunk);
  const std::string& topic = m.connections.at(e.connection).topic;
  try {
    if (c.compression == "none" || !c.complete) {
      // Read the record straight from the file.
      const std::uint64_t at = c.data_pos + e.offset;
      const auto lens = m.read_at(at, 4);
      ByteReader r(lens);
      const std::uint32_t hl = r.u32("message record header length");
      if (e.offset + 8ull + hl > c.data_size) throw Overrun("message record header past the chunk");
      const auto dl_bytes = m.read_at(at + 4 + hl, 4);
      ByteReader r2(dl_bytes);
      const std::uint32_t dl = r2.u32("message record data length");
      if (e.offset + 8ull + hl + dl > c.data_size) throw Overrun("message data past the chunk");
      auto out = m.read_at(at + 8 + hl, std::min<std::size_t>(dl, max_bytes));
      if (out.size() != std::min<std::size_t>(dl, max_bytes)) throw Overrun("message data past the end of file");
      return out;
    }
    std::shared_ptr<const std::vector<std::uint8_t>> data;
    try {
      data = m.chunk_data(e.chunk);
    } catch (const InputError& ex) {
      throw InputError(m.path_str, "topic " + topic + ": " + ex.reason());
    }
    const auto msg = message_data(*data, e.offset);
    return {msg.begin(), msg.begin() + static_cast<std::ptrdiff_t>(std::min(msg.size(), max_bytes))};
  } catch (const Overrun& ex) {
    m.fail(c.data_pos + e.offset, "topic " + topic + ": " + ex.what() + " (corrupt chunk " +
                                      std::to_string(e.chunk) + ")");
  }
}

std::vector<std::uint8_t> BagReader::read(const BagIndexEntry& e) const {
  return read_prefix(e, SIZE_MAX);
}

}  // namespace liotrack
