#include "liotrack/rosbag/rosbag_dataset.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "bytes.hpp"
#include "liotrack/core/errors.hpp"
#include "liotrack/rosbag/bag_reader.hpp"
#include "liotrack/rosbag/ros_messages.hpp"

namespace liotrack {

void RosbagConfig::validate() const {
  require(t_lidar_imu.allFinite(), "t_lidar_imu", "must be finite (m)");
  require(rpy_lidar_imu.allFinite(), "rpy_lidar_imu", "must be finite (rad)");
  require(std::isfinite(time_offset), "time_offset", "must be finite (s)");
  require(std::isfinite(detection_tolerance) && detection_tolerance >= 0.0, "detection_tolerance",
          "must be finite and >= 0 (s)");
  require(lidar_topic != "none", "lidar_topic", "the LiDAR topic cannot be disabled");
  cloud.validate();
}

namespace {

constexpr double kGravity = 9.80665;  // m/s^2, standard gravity (acc-in-g drivers)

struct Stamped {
  std::int64_t stamp_ns;  // header stamp + time offset
  BagIndexEntry entry;
};

// Seconds of a stamp in ns (division: correctly rounded).
double seconds(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

// Keeps the first of equal stamps after a stable sort by stamp; returns how many were removed.
template <class T, class Key>
std::size_t sort_unique(std::vector<T>& v, Key key) {
  std::stable_sort(v.begin(), v.end(), [&](const T& a, const T& b) { return key(a) < key(b); });
  const auto end = std::unique(v.begin(), v.end(), [&](const T& a, const T& b) { return key(a) == key(b); });
  const auto removed = static_cast<std::size_t>(v.end() - end);
  v.erase(end, v.end());
  return removed;
}

// The value stamped nearest to t within tol (ns), in a vector sorted by stamp.
template <class T>
const T* nearest(const std::vector<std::pair<std::int64_t, T>>& v, std::int64_t t, std::int64_t tol) {
  const auto it = std::lower_bound(v.begin(), v.end(), t, [](const auto& a, std::int64_t x) { return a.first < x; });
  const std::pair<std::int64_t, T>* best = nullptr;
  if (it != v.end() && it->first - t <= tol) best = &*it;
  if (it != v.begin()) {
    const auto p = std::prev(it);
    if (t - p->first <= tol && (!best || t - p->first < best->first - t)) best = &*p;
  }
  return best ? &best->second : nullptr;
}

// Shortest chain of static transforms from frame `a` to frame `b`: T_a_b.
std::optional<SE3> static_chain(const std::vector<ros::Transform>& tfs, const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return std::nullopt;
  if (a == b) return SE3();
  std::map<std::string, std::vector<std::pair<std::string, SE3>>> edges;  // T_from_to
  for (const auto& t : tfs) {
    edges[t.header.frame_id].push_back({t.child_frame_id, t.T_parent_child});
    edges[t.child_frame_id].push_back({t.header.frame_id, t.T_parent_child.inverse()});
  }
  std::map<std::string, SE3> T_a;  // T_a_frame of the frames reached
  T_a[a] = SE3();
  std::deque<std::string> queue{a};
  while (!queue.empty()) {
    const std::string f = queue.front();
    queue.pop_front();
    for (const auto& [g, T_f_g] : edges[f]) {
      if (T_a.count(g)) continue;
      T_a[g] = T_a[f] * T_f_g;
      if (g == b) return T_a[g];
      queue.push_back(g);
    }
  }
  return std::nullopt;
}

}  // namespace

struct RosbagDataset::Impl {
  RosbagConfig config;
  WarningSink warnings;
  std::string path;
  BagReader reader;
  DatasetInfo info;
  Calibration calibration;
  RosbagTopics topics;
  std::string lidar_frame, imu_frame;
  ExtrinsicSource extrinsic = ExtrinsicSource::Config;
  std::int64_t offset_ns = 0;

  std::vector<Stamped> sweeps;
  std::vector<ImuSample> imu;
  std::vector<GnssFix> gnss;
  Trajectory gt;
  std::vector<std::vector<Object3D>> detections;  // per frame
  mutable std::atomic<std::size_t> dropped{0};
  mutable std::atomic<bool> warned_drop{false};

  Impl(const std::filesystem::path& p, const RosbagConfig& c, const WarningSink& w)
      : config(c), warnings(w), path(p.string()), reader(p, w) {}

  [[noreturn]] void fail(const std::string& topic, const std::string& what) const {
    throw InputError(path, "topic " + topic + ": " + what);
  }

  std::string topic_list() const {
    std::string s;
    std::set<std::string> seen;
    for (const auto& c : reader.connections()) {
      if (!seen.insert(c.topic).second) continue;
      if (!s.empty()) s += ", ";
      s += c.topic + " [" + c.type + "]";
    }
    return s.empty() ? "none" : s;
  }

  // Resolves a topic: named (must exist with one of `types`), "none", or the only one of the types.
  std::string resolve(const std::string& name, std::initializer_list<std::string_view> types, const char* field,
                      bool auto_detect, bool ambiguous_is_error) {
    const auto type_ok = [&](const std::string& t) {
      return std::find(types.begin(), types.end(), t) != types.end();
    };
    std::string wanted;
    for (const auto t : types) wanted += (wanted.empty() ? "" : " or ") + std::string(t);
    if (name == "none") return {};
    if (!name.empty()) {
      const auto conns = reader.connections_of(name);
      if (conns.empty()) {
        throw InputError(path, "topic " + name + " (bag." + field + ") is not in the bag; it has: " + topic_list());
      }
      for (const auto c : conns) {
        const auto& type = reader.connections()[c].type;
        if (!type_ok(type)) fail(name, "has type " + type + ", expected " + wanted + " (bag." + field + ")");
      }
      return name;
    }
    if (!auto_detect) return {};
    std::set<std::string> found;
    for (const auto& c : reader.connections()) {
      if (type_ok(c.type)) found.insert(c.topic);
    }
    if (found.size() == 1) return *found.begin();
    if (found.size() > 1) {
      std::string list;
      for (const auto& t : found) list += (list.empty() ? "" : ", ") + t;
      const std::string msg = "several " + wanted + " topics (" + list + "): set bag." + field;
      if (ambiguous_is_error) throw InputError(path, msg);
      warn(warnings, path + ": " + msg + "; none is read");
    }
    return {};
  }

  std::vector<BagIndexEntry> entries(const std::string& topic) const {
    return reader.entries_of(reader.connections_of(topic));
  }

  // Messages read ahead in one pass over the chunks (each compressed chunk is decompressed
  // once, not once per topic): whole messages of the small topics, the leading bytes of sweeps.
  std::unordered_map<std::uint64_t, std::vector<std::uint8_t>> preloaded;
  static constexpr std::size_t kSweepPrefix = 512;  // bytes: the header of a sweep, for its stamp
  static std::uint64_t key(const BagIndexEntry& e) { return (std::uint64_t{e.chunk} << 32) | e.offset; }

  void preload(const std::vector<std::string>& small_topics) {
    std::vector<std::pair<BagIndexEntry, std::size_t>> wanted;
    for (const auto& e : entries(topics.lidar)) wanted.emplace_back(e, kSweepPrefix);
    for (const auto& t : small_topics) {
      if (t.empty()) continue;
      for (const auto& e : entries(t)) wanted.emplace_back(e, SIZE_MAX);
    }
    std::sort(wanted.begin(), wanted.end(), [](const auto& a, const auto& b) { return key(a.first) < key(b.first); });
    for (const auto& [e, n] : wanted) preloaded[key(e)] = reader.read_prefix(e, n);
  }

  // A preloaded message (moved out: each is decoded once), or read now.
  std::vector<std::uint8_t> take(const BagIndexEntry& e) {
    const auto it = preloaded.find(key(e));
    if (it == preloaded.end()) return reader.read(e);
    auto out = std::move(it->second);
    preloaded.erase(it);
    return out;
  }

  void open();
  void read_sweep_index();
  void read_imu(std::vector<std::pair<std::int64_t, Quat>>& orientations);
  void read_gnss(const std::vector<std::pair<std::int64_t, Quat>>& orientations);
  void read_tf_static();
  void read_gt();
  void read_detections();
};

void RosbagDataset::Impl::open() {
  config.validate();
  offset_ns = std::llround(config.time_offset * 1e9);
  topics.lidar = resolve(config.lidar_topic, {ros::kPointCloud2}, "lidar_topic", true, true);
  if (topics.lidar.empty()) {
    throw InputError(path, "no sensor_msgs/PointCloud2 topic (bag.lidar_topic); the bag has: " + topic_list());
  }
  topics.imu = resolve(config.imu_topic, {ros::kImu}, "imu_topic", true, true);
  topics.gnss = resolve(config.gnss_topic, {ros::kNavSatFix}, "gnss_topic", true, false);
  topics.gnss_velocity =
      topics.gnss.empty() ? std::string() : resolve(config.gnss_velocity_topic, {ros::kTwistStamped}, "gnss_velocity_topic", true, false);
  topics.gt = resolve(config.gt_topic, {ros::kOdometry, ros::kPoseStamped}, "gt_topic", false, false);
  topics.detections = resolve(config.detections_topic, {ros::kMarkerArray}, "detections_topic", true, false);
  if (config.use_tf_static && !config.tf_static_topic.empty() && config.tf_static_topic != "none" &&
      !reader.connections_of(config.tf_static_topic).empty()) {
    topics.tf_static = resolve(config.tf_static_topic, {ros::kTfMessage}, "tf_static_topic", false, false);
  }

  preload({topics.imu, topics.gnss, topics.gnss_velocity, topics.gt, topics.detections, topics.tf_static});
  read_sweep_index();
  std::vector<std::pair<std::int64_t, Quat>> orientations;
  read_imu(orientations);
  read_gnss(orientations);
  calibration.T_lidar_imu = SE3(SO3::from_rpy(config.rpy_lidar_imu.x(), config.rpy_lidar_imu.y(), config.rpy_lidar_imu.z()),
                                config.t_lidar_imu);
  read_tf_static();
  read_gt();
  read_detections();
  preloaded.clear();

  info.name = std::filesystem::path(path).stem().string();
  info.num_frames = sweeps.size();
  if (sweeps.size() >= 2) {
    info.lidar_rate = static_cast<double>(sweeps.size() - 1) / seconds(sweeps.back().stamp_ns - sweeps.front().stamp_ns);
  }
  info.has_lidar = true;
  info.has_imu = !imu.empty();
  info.has_gnss = !gnss.empty();
  info.has_detections = !topics.detections.empty();
  info.has_gt_poses = !gt.empty();
}

void RosbagDataset::Impl::read_sweep_index() {
  const auto all = entries(topics.lidar);
  if (all.empty()) fail(topics.lidar, "has no messages");
  std::size_t zero_stamps = 0;
  std::size_t out_of_order = 0;
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  for (const auto& e : all) {
    if (config.max_frames > 0 && sweeps.size() >= config.max_frames) break;
    auto prefix = take(e);
    ros::Header h;
    try {
      if (sweeps.empty() || prefix.size() == kSweepPrefix) {
        try {
          h = ros::decode_header(prefix);
        } catch (const std::invalid_argument&) {
          prefix = reader.read(e);  // a frame_id longer than the prefix
          h = ros::decode_header(prefix);
        }
      } else {
        h = ros::decode_header(prefix);
      }
    } catch (const std::exception& ex) {
      fail(topics.lidar, ex.what());
    }
    if (sweeps.empty()) {
      prefix = reader.read(e);  // the whole first sweep, for its field list
      lidar_frame = h.frame_id;
      // The field list follows the header: check for x, y, z once, here.
      try {
        rosbag_detail::ByteReader r(prefix);
        r.skip(16 + h.frame_id.size() + 8, "header, height, width");
        const std::uint32_t n = r.u32("fields");
        std::set<std::string> names;
        for (std::uint32_t k = 0; k < n; ++k) {
          names.insert(std::string(r.string("fields.name")));
          r.skip(9, "fields");
        }
        if (!names.count("x") || !names.count("y") || !names.count("z")) {
          std::string list;
          for (const auto& s : names) list += (list.empty() ? "" : " ") + s;
          fail(topics.lidar, "PointCloud2 has no x, y and z fields (fields: " + (list.empty() ? "none" : list) + ")");
        }
      } catch (const rosbag_detail::Overrun& ex) {
        fail(topics.lidar, std::string("PointCloud2 cut short: ") + ex.what());
      }
    }
    std::int64_t stamp = h.stamp_ns;
    if (stamp == 0) {
      stamp = e.time_ns;
      ++zero_stamps;
    }
    if (stamp < last) ++out_of_order;
    last = std::max(last, stamp);
    sweeps.push_back({stamp + offset_ns, e});
  }
  if (zero_stamps > 0) {
    warn(warnings, path + ": topic " + topics.lidar + ": " + std::to_string(zero_stamps) +
                       " sweeps have header stamp 0; their record time is used");
  }
  if (out_of_order > 0) {
    warn(warnings, path + ": topic " + topics.lidar + ": " + std::to_string(out_of_order) +
                       " sweeps are out of stamp order in the bag; sorted by header stamp");
  }
  const std::size_t dup = sort_unique(sweeps, [](const Stamped& s) { return s.stamp_ns; });
  if (dup > 0) {
    warn(warnings, path + ": topic " + topics.lidar + ": " + std::to_string(dup) +
                       " sweeps with a duplicate header stamp skipped (the first is kept)");
  }
}

void RosbagDataset::Impl::read_imu(std::vector<std::pair<std::int64_t, Quat>>& orientations) {
  if (topics.imu.empty()) return;
  std::vector<std::pair<std::int64_t, ImuSample>> samples;
  std::size_t bad = 0;
  for (const auto& e : entries(topics.imu)) {
    ros::Imu m;
    try {
      m = ros::decode_imu(take(e));
    } catch (const std::invalid_argument& ex) {
      fail(topics.imu, ex.what());
    }
    if (imu_frame.empty()) imu_frame = m.header.frame_id;
    const std::int64_t t = (m.header.stamp_ns != 0 ? m.header.stamp_ns : e.time_ns) + offset_ns;
    ImuSample s;
    s.t = seconds(t);
    s.gyro = m.angular_velocity;
    s.acc = config.imu_acc_in_g ? Vec3(kGravity * m.linear_acceleration) : m.linear_acceleration;
    if (!s.gyro.allFinite() || !s.acc.allFinite()) {
      ++bad;
      continue;
    }
    samples.emplace_back(t, s);
    if (m.has_orientation && m.orientation.coeffs().allFinite()) orientations.emplace_back(t, m.orientation);
  }
  if (bad > 0) {
    warn(warnings, path + ": topic " + topics.imu + ": " + std::to_string(bad) + " samples with NaN/inf skipped");
  }
  const std::size_t dup = sort_unique(samples, [](const auto& s) { return s.first; });
  if (dup > 0) {
    warn(warnings, path + ": topic " + topics.imu + ": " + std::to_string(dup) +
                       " samples with a duplicate stamp skipped (the first is kept)");
  }
  sort_unique(orientations, [](const auto& s) { return s.first; });
  imu.reserve(samples.size());
  for (auto& s : samples) imu.push_back(s.second);
}

void RosbagDataset::Impl::read_gnss(const std::vector<std::pair<std::int64_t, Quat>>& orientations) {
  if (topics.gnss.empty()) return;
  constexpr std::int64_t kMatchNs = 1000000;  // 1 ms: attitude/velocity messages of the same fix
  std::vector<std::pair<std::int64_t, Vec3>> velocities;
  if (!topics.gnss_velocity.empty()) {
    for (const auto& e : entries(topics.gnss_velocity)) {
      ros::TwistStamped m;
      try {
        m = ros::decode_twist_stamped(take(e));
      } catch (const std::invalid_argument& ex) {
        fail(topics.gnss_velocity, ex.what());
      }
      if (m.linear.allFinite()) velocities.emplace_back((m.header.stamp_ns ? m.header.stamp_ns : e.time_ns) + offset_ns, m.linear);
    }
    std::stable_sort(velocities.begin(), velocities.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  std::vector<std::pair<std::int64_t, GnssFix>> fixes;
  std::size_t no_fix = 0;
  std::size_t bad = 0;
  for (const auto& e : entries(topics.gnss)) {
    ros::NavSatFix m;
    try {
      m = ros::decode_nav_sat_fix(take(e));
    } catch (const std::invalid_argument& ex) {
      fail(topics.gnss, ex.what());
    }
    if (m.status < 0) {
      ++no_fix;
      continue;
    }
    if (!std::isfinite(m.latitude) || !std::isfinite(m.longitude) || !std::isfinite(m.altitude)) {
      ++bad;
      continue;
    }
    const std::int64_t t = (m.header.stamp_ns != 0 ? m.header.stamp_ns : e.time_ns) + offset_ns;
    GnssFix f;
    f.t = seconds(t);
    f.latitude = m.latitude;
    f.longitude = m.longitude;
    f.altitude = m.altitude;
    if (m.covariance_type > 0) {
      const Vec3 var(m.position_covariance[0], m.position_covariance[4], m.position_covariance[8]);
      if (var.allFinite() && (var.array() > 0.0).all()) f.position_std = var.cwiseSqrt();
    }
    if (config.gnss_attitude_from_imu) {
      if (const Quat* q = nearest(orientations, t, kMatchNs)) f.rpy = SO3(*q).rpy();
    }
    if (const Vec3* v = nearest(velocities, t, kMatchNs)) f.velocity_enu = *v;
    fixes.emplace_back(t, f);
  }
  if (no_fix > 0) {
    warn(warnings, path + ": topic " + topics.gnss + ": " + std::to_string(no_fix) + " fixes with status NO_FIX skipped");
  }
  if (bad > 0) {
    warn(warnings, path + ": topic " + topics.gnss + ": " + std::to_string(bad) + " fixes with NaN/inf skipped");
  }
  const std::size_t dup = sort_unique(fixes, [](const auto& s) { return s.first; });
  if (dup > 0) {
    warn(warnings, path + ": topic " + topics.gnss + ": " + std::to_string(dup) +
                       " fixes with a duplicate stamp skipped (the first is kept)");
  }
  for (auto& f : fixes) gnss.push_back(f.second);
}

void RosbagDataset::Impl::read_tf_static() {
  if (topics.tf_static.empty() || imu_frame.empty()) return;
  std::vector<ros::Transform> tfs;
  for (const auto& e : entries(topics.tf_static)) {
    try {
      const auto m = ros::decode_tf_message(take(e));
      tfs.insert(tfs.end(), m.begin(), m.end());
    } catch (const std::invalid_argument& ex) {
      fail(topics.tf_static, ex.what());
    }
  }
  if (const auto T = static_chain(tfs, lidar_frame, imu_frame)) {
    calibration.T_lidar_imu = *T;
    extrinsic = ExtrinsicSource::TfStatic;
  } else {
    warn(warnings, path + ": " + topics.tf_static + " does not connect '" + lidar_frame + "' and '" + imu_frame +
                       "'; T_lidar_imu is taken from the config (bag.t_lidar_imu, bag.rpy_lidar_imu)");
  }
}

void RosbagDataset::Impl::read_gt() {
  if (topics.gt.empty()) return;
  const SE3 T_imu_lidar = calibration.T_lidar_imu.inverse();
  std::vector<StampedPose> poses;
  std::size_t bad = 0;
  std::size_t assumed = 0;
  for (const auto& e : entries(topics.gt)) {
    const auto& type = reader.connections()[e.connection].type;
    ros::Odometry m;
    try {
      const auto bytes = take(e);
      m = type == ros::kOdometry ? ros::decode_odometry(bytes) : ros::decode_pose_stamped(bytes);
    } catch (const std::invalid_argument& ex) {
      fail(topics.gt, ex.what());
    }
    if (!m.pose.translation().allFinite() || !m.pose.so3().quaternion().coeffs().allFinite()) {
      ++bad;
      continue;
    }
    bool imu_body = config.gt_body == GtBody::Imu;
    if (config.gt_body == GtBody::Auto) {
      imu_body = !imu_frame.empty() && m.child_frame_id == imu_frame && imu_frame != lidar_frame;
      if (!imu_body && m.child_frame_id != lidar_frame) ++assumed;
    }
    const std::int64_t t = (m.header.stamp_ns != 0 ? m.header.stamp_ns : e.time_ns) + offset_ns;
    poses.push_back({seconds(t), imu_body ? m.pose * T_imu_lidar : m.pose});
  }
  if (assumed > 0) {
    warn(warnings, path + ": topic " + topics.gt + ": " + std::to_string(assumed) +
                       " poses name neither the LiDAR nor the IMU frame; taken as LiDAR poses (bag.gt_body)");
  }
  if (bad > 0) warn(warnings, path + ": topic " + topics.gt + ": " + std::to_string(bad) + " poses with NaN/inf skipped");
  const std::size_t dup = sort_unique(poses, [](const StampedPose& p) { return p.t; });
  if (dup > 0) {
    warn(warnings, path + ": topic " + topics.gt + ": " + std::to_string(dup) +
                       " poses with a duplicate stamp skipped (the first is kept)");
  }
  gt = Trajectory(std::move(poses));
}

void RosbagDataset::Impl::read_detections() {
  detections.assign(sweeps.size(), {});
  if (topics.detections.empty() || sweeps.empty()) return;
  const auto tol = static_cast<std::int64_t>(std::llround(config.detection_tolerance * 1e9));
  std::size_t unmatched = 0;
  for (const auto& e : entries(topics.detections)) {
    std::vector<ros::Marker> markers;
    try {
      markers = ros::decode_marker_array(take(e));
    } catch (const std::invalid_argument& ex) {
      fail(topics.detections, ex.what());
    }
    std::vector<const ros::Marker*> cubes;
    for (const auto& m : markers) {
      if (m.type == ros::Marker::Cube && m.action == ros::Marker::Add) cubes.push_back(&m);
    }
    const std::int64_t stamp =
        (cubes.empty() || cubes.front()->header.stamp_ns == 0 ? e.time_ns : cubes.front()->header.stamp_ns) + offset_ns;
    const auto it = std::lower_bound(sweeps.begin(), sweeps.end(), stamp,
                                     [](const Stamped& s, std::int64_t t) { return s.stamp_ns < t; });
    std::size_t best = sweeps.size();
    if (it != sweeps.end() && it->stamp_ns - stamp <= tol) best = static_cast<std::size_t>(it - sweeps.begin());
    if (it != sweeps.begin() && stamp - std::prev(it)->stamp_ns <= tol &&
        (best == sweeps.size() || stamp - std::prev(it)->stamp_ns < it->stamp_ns - stamp)) {
      best = static_cast<std::size_t>(std::prev(it) - sweeps.begin());
    }
    if (best == sweeps.size()) {
      ++unmatched;
      continue;
    }
    for (const auto* m : cubes) {
      Object3D o;
      o.frame = static_cast<int>(best);
      o.id = -1;
      o.cls = class_from_string(m->ns).value_or(ObjectClass::Unknown);
      o.box = Box3{m->pose.translation(), m->scale, m->pose.so3().yaw()};
      char* end = nullptr;
      const double score = std::strtod(m->text.c_str(), &end);
      o.score = end != m->text.c_str() && std::isfinite(score) ? score : 1.0;
      detections[best].push_back(o);
    }
  }
  if (unmatched > 0) {
    warn(warnings, path + ": topic " + topics.detections + ": " + std::to_string(unmatched) +
                       " MarkerArrays match no sweep within " + std::to_string(config.detection_tolerance) +
                       " s and are skipped");
  }
}

RosbagDataset::RosbagDataset(const std::filesystem::path& bag, const RosbagConfig& config, const WarningSink& warnings)
    : impl_(std::make_unique<Impl>(bag, config, warnings)) {
  impl_->open();
}

RosbagDataset::~RosbagDataset() = default;

const DatasetInfo& RosbagDataset::info() const { return impl_->info; }
const Calibration& RosbagDataset::calibration() const { return impl_->calibration; }
const RosbagTopics& RosbagDataset::topics() const { return impl_->topics; }
const std::string& RosbagDataset::lidar_frame_id() const { return impl_->lidar_frame; }
const std::string& RosbagDataset::imu_frame_id() const { return impl_->imu_frame; }
ExtrinsicSource RosbagDataset::extrinsic_source() const { return impl_->extrinsic; }
const Trajectory& RosbagDataset::ground_truth() const { return impl_->gt; }
std::size_t RosbagDataset::dropped_points() const { return impl_->dropped.load(); }

Frame RosbagDataset::frame(std::size_t i) const {
  const Impl& m = *impl_;
  if (i >= m.sweeps.size()) {
    throw std::out_of_range("RosbagDataset::frame: index " + std::to_string(i) + " >= " + std::to_string(m.sweeps.size()));
  }
  const Stamped& s = m.sweeps[i];
  Frame f;
  f.index = i;
  f.stamp = seconds(s.stamp_ns);
  DecodedCloud d;
  try {
    const auto bytes = m.reader.read(s.entry);
    PointCloud2View view = parse_point_cloud2(bytes);
    view.stamp_ns = s.stamp_ns - m.offset_ns;  // the stamp the times refer to (record time if the header's is 0)
    d = decode_point_cloud2(view, m.config.cloud);
  } catch (const std::invalid_argument& ex) {
    m.fail(m.topics.lidar, "sweep " + std::to_string(i) + " (stamp " + std::to_string(f.stamp) + " s): " + ex.what());
  }
  f.cloud = std::move(d.cloud);
  const std::size_t dropped = d.dropped_non_finite + d.dropped_near;
  if (dropped > 0) {
    m.dropped += dropped;
    if (!m.warned_drop.exchange(true)) {
      warn(m.warnings, m.path + ": topic " + m.topics.lidar + ": sweep " + std::to_string(i) + ": " +
                           std::to_string(d.dropped_non_finite) + " points with NaN/inf and " +
                           std::to_string(d.dropped_near) +
                           " closer than cloud.min_range dropped (later drops are counted in dropped_points())");
    }
  }
  // Samples in (previous stamp, stamp]; frame 0 takes everything up to its stamp.
  const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : seconds(m.sweeps[i - 1].stamp_ns);
  const auto range = [&](const auto& v, auto& out) {
    auto a = std::upper_bound(v.begin(), v.end(), lo, [](double t, const auto& x) { return t < x.t; });
    auto b = std::upper_bound(v.begin(), v.end(), f.stamp, [](double t, const auto& x) { return t < x.t; });
    out.assign(a, b);
  };
  range(m.imu, f.imu);
  range(m.gnss, f.gnss);
  f.detections = m.detections[i];
  if (!m.gt.empty()) {
    const auto& poses = m.gt.poses();
    const auto it = std::lower_bound(poses.begin(), poses.end(), f.stamp,
                                     [](const StampedPose& p, double t) { return p.t < t; });
    if (it != poses.end() && std::abs(it->t - f.stamp) < 1e-6) {
      f.T_world_lidar_gt = it->T_world_body;
    } else if (it != poses.begin() && std::abs(std::prev(it)->t - f.stamp) < 1e-6) {
      f.T_world_lidar_gt = std::prev(it)->T_world_body;
    } else {
      f.T_world_lidar_gt = m.gt.at(f.stamp);
    }
  }
  return f;
}

}  // namespace liotrack
