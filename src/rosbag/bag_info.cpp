#include "liotrack/rosbag/bag_info.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "liotrack/rosbag/bag_reader.hpp"

namespace liotrack {

BagInfo read_bag_info(const std::filesystem::path& path, const WarningSink& warnings) {
  const BagReader reader(path, warnings);
  BagInfo info;
  info.path = path;
  info.file_size = reader.file_size();
  info.indexed = reader.indexed();
  info.chunks = reader.chunks().size();
  for (const auto& c : reader.chunks()) {
    info.chunks_bz2 += c.compression == "bz2";
    info.chunks_lz4 += c.compression == "lz4";
  }
  info.messages = reader.index().size();
  std::map<std::string, BagTopicInfo> topics;
  std::map<std::string, std::size_t> connections;
  for (const auto& c : reader.connections()) {
    auto& t = topics[c.topic];
    t.topic = c.topic;
    if (t.type.empty()) t.type = c.type;
    ++connections[c.topic];
  }
  bool any = false;
  for (const auto& e : reader.index()) {
    const double t = static_cast<double>(e.time_ns) / 1e9;
    auto& ti = topics[reader.connections()[e.connection].topic];
    if (ti.count == 0) ti.first = t;
    ti.last = std::max(ti.last, t);
    ti.first = std::min(ti.first, t);
    ++ti.count;
    if (!any) info.start = info.end = t;
    info.start = std::min(info.start, t);
    info.end = std::max(info.end, t);
    any = true;
  }
  for (auto& [name, t] : topics) {
    t.connections = connections[name];
    if (t.count >= 2 && t.last > t.first) t.rate = static_cast<double>(t.count - 1) / (t.last - t.first);
    info.topics.push_back(t);
  }
  return info;
}

std::string format_bag_info(const BagInfo& info) {
  char buf[512];
  std::string s;
  const auto line = [&](const char* label, const std::string& value) { s += std::string(label) + value + "\n"; };
  line("path:        ", info.path.string());
  std::snprintf(buf, sizeof(buf), "%.3f s", info.duration());
  line("duration:    ", buf);
  std::snprintf(buf, sizeof(buf), "%.6f", info.start);
  line("start:       ", buf);
  std::snprintf(buf, sizeof(buf), "%.6f", info.end);
  line("end:         ", buf);
  std::snprintf(buf, sizeof(buf), "%.1f MB (%llu bytes)", static_cast<double>(info.file_size) / 1e6,
                static_cast<unsigned long long>(info.file_size));
  line("size:        ", buf);
  line("messages:    ", std::to_string(info.messages));
  std::snprintf(buf, sizeof(buf), "%zu chunks: %zu none, %zu bz2, %zu lz4", info.chunks,
                info.chunks - info.chunks_bz2 - info.chunks_lz4, info.chunks_bz2, info.chunks_lz4);
  line("compression: ", buf);
  if (!info.indexed) line("index:       ", "missing (unfinished or cut recording; indexed from the chunks)");
  std::size_t width = 0;
  for (const auto& t : info.topics) width = std::max(width, t.topic.size());
  bool first = true;
  for (const auto& t : info.topics) {
    std::snprintf(buf, sizeof(buf), "%-*s %8zu msgs @ %8.2f Hz : %s%s", static_cast<int>(width), t.topic.c_str(),
                  t.count, t.rate, t.type.c_str(),
                  t.connections > 1 ? (" (" + std::to_string(t.connections) + " connections)").c_str() : "");
    line(first ? "topics:      " : "             ", buf);
    first = false;
  }
  return s;
}

}  // namespace liotrack
