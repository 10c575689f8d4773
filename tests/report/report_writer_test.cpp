// The run report: each section's numbers against the input (summary.json read back, HTML
// text), pictures non-blank, the viewer data decoded and compared, optional parts absent, bad
// data and write failures.
#include "liotrack/report/report_writer.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <unistd.h>

#include "liotrack/report/index_map.hpp"
#include "sample_report.hpp"
#include "testing/testing.hpp"

namespace liotrack::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The HTML of <section id="id"> ... </section>; "" when absent.
std::string section(const std::string& html, const std::string& id) {
  const auto b = html.find("<section id=\"" + id + "\">");
  if (b == std::string::npos) return "";
  return html.substr(b, html.find("</section>", b) - b);
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

double metric(const FlatMetrics& m, const std::string& name) {
  for (const auto& nv : m) {
    if (nv.name == name) return nv.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

/// Fraction of pixels that are not white and the number of distinct colours of a PNG.
std::pair<double, std::size_t> png_content(const fs::path& p) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(p.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << p;
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const unsigned char* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::size_t non_white = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint32_t v;
      std::memcpy(&v, d + y * stride + 4 * x, 4);
      non_white += (v & 0xffffffu) != 0xffffffu;
      colours.insert(v);
    }
  }
  cairo_surface_destroy(s);
  return {w * h > 0 ? double(non_white) / (w * h) : 0.0, colours.size()};
}

std::vector<std::uint8_t> unbase64(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    if (v < 0) continue;  // '=' padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

std::vector<float> floats(const std::string& b64) {
  const auto bytes = unbase64(b64);
  std::vector<float> f(bytes.size() / 4);
  std::memcpy(f.data(), bytes.data(), 4 * f.size());
  return f;
}

json viewer_data(const fs::path& dir) {
  const std::string js = read_text(dir / "viewer_data.js");
  const std::string prefix = "window.LIOTRACK_VIEWER_DATA = ";
  EXPECT_EQ(js.rfind(prefix, 0), 0u);
  return json::parse(js.substr(prefix.size(), js.rfind(';') - prefix.size()));
}

/// A stand-in for the bundled viewer script, so the tests do not need npm.
ReportConfig test_config(const fs::path& dir) {
  ReportConfig c;
  c.viewer_script = liotrack::testing::write_file(dir / "fake_viewer.js", "// viewer\n").string();
  return c;
}

class SampleReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test in its own process, in parallel: one folder per process.
    dir_ = new fs::path(fs::temp_directory_path() / "liotrack_tests" /
                        ("SampleReport." + std::to_string(::getpid())) / "report");
    fs::remove_all(dir_->parent_path());
    report_ = new RunReport(testing::make_sample_report());
    write_report(*report_, *dir_, test_config(dir_->parent_path()),
                 [](const std::string& w) { warnings_.push_back(w); });
    html_ = new std::string(read_text(*dir_ / "index.html"));
    summary_ = new json(json::parse(read_text(*dir_ / "summary.json")));
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->parent_path());
    delete dir_;
    delete report_;
    delete html_;
    delete summary_;
  }
  static inline fs::path* dir_ = nullptr;
  static inline RunReport* report_ = nullptr;
  static inline std::string* html_ = nullptr;
  static inline json* summary_ = nullptr;
  static inline std::vector<std::string> warnings_{};
};

TEST_F(SampleReport, EverySectionIsThereInOrder) {
  EXPECT_EQ((*summary_)["sections"], json({"trajectory", "tracking", "map", "obstacles", "timing", "memory",
                                           "tables", "viewer", "provenance"}));
  std::size_t last = 0;
  for (const auto& id : (*summary_)["sections"]) {
    const auto at = html_->find("<section id=\"" + id.get<std::string>() + "\">");
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last);
    last = at;
  }
  EXPECT_TRUE(contains(*html_, "</html>"));
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(SampleReport, TrajectoryNumbersMatchTheInput) {
  const json& j = (*summary_)["trajectory"];
  const ApeResult& ape = *report_->trajectory.ape;
  const RpeResult& rpe = *report_->trajectory.rpe;
  EXPECT_EQ(j["ape"]["translation_m.rmse"].get<double>(), ape.translation.rmse);
  EXPECT_EQ(j["ape"]["rotation_deg.max"].get<double>(), ape.rotation.max);
  EXPECT_EQ(j["rpe"]["translation_m.median"].get<double>(), rpe.translation.median);
  EXPECT_EQ(j["kitti"]["translation_percent"].get<double>(), report_->trajectory.kitti->translation_percent);
  EXPECT_EQ(j["estimate"]["poses"].get<std::size_t>(), 200u);
  EXPECT_EQ(j["ground_truth"]["path_length_m"].get<double>(), report_->trajectory.ground_truth->path_length());
  EXPECT_NEAR(j["estimate"]["duration_s"].get<double>(), 19.9, 1e-9);
  EXPECT_EQ(j["metrics"]["end_drift.translation_m"].get<double>(),
            metric(report_->trajectory.metrics, "end_drift.translation_m"));
  // The synthetic drift is 1 cm per pose in y: APE grows linearly to 1.99 m.
  EXPECT_NEAR(ape.translation.max, 1.99, 1e-9);
  const std::string s = section(*html_, "trajectory");
  for (const double v : {ape.translation.rmse, ape.translation.mean, ape.translation.max, ape.rotation.rmse,
                         rpe.translation.rmse, rpe.rotation.median, report_->trajectory.kitti->translation_percent,
                         report_->trajectory.kitti->per_length[0].rotation_deg_per_m}) {
    EXPECT_TRUE(contains(s, format_number(v))) << format_number(v);
  }
  EXPECT_TRUE(contains(s, "img/trajectory_top.png"));
  EXPECT_TRUE(contains(s, "img/ape_translation.png"));
}

TEST_F(SampleReport, TrackingIndexMapAndTables) {
  const json& j = (*summary_)["tracking"];
  EXPECT_EQ(j["frames"].get<std::size_t>(), 200u);
  EXPECT_EQ(j["ids"], json({1, 2, 3, 4, 5}));
  EXPECT_EQ(j["track_boxes"].get<std::size_t>(), 5u * 200u - 5u);
  const IndexMap m = build_index_map(report_->tracking.tracks);
  ASSERT_EQ(j["index_map"].size(), 5u);
  std::set<std::string> colours;
  for (std::size_t i = 0; i < 5; ++i) {
    const json& e = j["index_map"][i];
    EXPECT_EQ(e["id"].get<int>(), m.tracks[i].id);
    EXPECT_EQ(e["points"].get<std::size_t>(), m.tracks[i].id == 3 ? 195u : 200u);
    EXPECT_EQ(e["runs"].get<std::size_t>(), m.tracks[i].id == 3 ? 2u : 1u);  // the pause of id 3
    EXPECT_EQ(e["class"].get<std::string>(), m.tracks[i].id == 5 ? "Pedestrian" : "Car");
    colours.insert(e["color"].get<std::string>());
  }
  EXPECT_EQ(colours.size(), 5u);
  const std::string s = section(*html_, "tracking");
  for (const auto& c : colours) EXPECT_TRUE(contains(s, "background:" + c)) << c;  // the id table
  // The ablation table: every number of both rows, exactly in JSON, formatted in HTML.
  const MetricsTable& t = report_->tracking.tables[0];
  ASSERT_EQ(j["tables"].size(), 1u);
  EXPECT_EQ(j["tables"][0]["caption"], t.caption);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    EXPECT_EQ(j["tables"][0]["rows"][r]["name"], t.rows[r].name);
    EXPECT_TRUE(contains(s, "<th>" + t.rows[r].name + "</th>"));
    for (const auto& nv : t.rows[r].metrics) {
      const json& v = j["tables"][0]["rows"][r]["metrics"][nv.name];
      if (std::isfinite(nv.value)) {
        EXPECT_EQ(v.get<double>(), nv.value) << nv.name;
      } else {
        EXPECT_TRUE(v.is_null()) << nv.name;
      }
      std::string cell = ">";  // (not ">" + std::string: a GCC 12 -Wrestrict false positive)
      cell += format_number(nv.value);
      cell += "<";
      EXPECT_TRUE(contains(s, cell)) << nv.name;
    }
  }
}

TEST_F(SampleReport, MapCountsMatchBruteForce) {
  const json& j = (*summary_)["map"];
  const PointCloud& before = *report_->map.before;
  const std::size_t dynamic = static_cast<std::size_t>(
      std::count_if(before.label.begin(), before.label.end(), [](std::int32_t l) { return l > 0; }));
  EXPECT_GT(dynamic, 0u);
  EXPECT_EQ(j["before"]["points"].get<std::size_t>(), before.size());
  EXPECT_EQ(j["before"]["dynamic_points"].get<std::size_t>(), dynamic);
  EXPECT_EQ(j["after"]["dynamic_points"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["removed_points"].get<double>(), double(before.size() - report_->map.after->size()));
  EXPECT_LE(j["before"]["drawn_points"].get<std::size_t>(), ReportConfig{}.figure_max_points);
  EXPECT_EQ(j["metrics"]["rejection_rate"].get<double>(), 1.0);
  const std::string s = section(*html_, "map");
  EXPECT_TRUE(contains(s, format_number(double(before.size()))));
  EXPECT_TRUE(contains(s, format_number(double(dynamic))));
  EXPECT_TRUE(contains(s, "img/map_before.png"));
  EXPECT_TRUE(contains(s, "img/map_after.png"));
}

TEST_F(SampleReport, ObstacleSeriesMatchBruteForce) {
  const json& j = (*summary_)["obstacles"];
  EXPECT_EQ(j["frame"], "ENU");
  EXPECT_EQ(j["platform_poses"].get<std::size_t>(), 120u);
  EXPECT_DOUBLE_EQ(j["t0"].get<double>(), 50.0);
  const std::string s = section(*html_, "obstacles");
  for (std::size_t k = 0; k < 2; ++k) {
    const ObstacleSeries& o = report_->obstacles.obstacles[k];
    double wmin = 1e9, wmax = -1e9, lsum = 0;
    for (const auto& x : o.samples) {
      wmin = std::min(wmin, x.width);
      wmax = std::max(wmax, x.width);
      lsum += x.length;
    }
    const json& e = j["obstacles"][k];
    EXPECT_EQ(e["id"].get<int>(), o.id);
    EXPECT_EQ(e["samples"].get<std::size_t>(), 100u);
    EXPECT_EQ(e["width"]["min"].get<double>(), wmin);
    EXPECT_EQ(e["width"]["max"].get<double>(), wmax);
    EXPECT_NEAR(e["length"]["mean"].get<double>(), lsum / 100.0, 1e-12);
    EXPECT_TRUE(contains(s, format_number(wmax)));
  }
  for (const char* f : {"obstacle_trajectories", "obstacle_width", "obstacle_length"}) {
    EXPECT_TRUE(contains(s, std::string("img/") + f + ".png")) << f;
  }
}

TEST_F(SampleReport, TimingMemoryTablesAndProvenance) {
  const json& j = (*summary_)["timing"];
  EXPECT_EQ(j["frames"].get<std::size_t>(), 200u);
  ASSERT_EQ(j["stages"].size(), 3u);
  // Brute force: the median of the registration times by sorting.
  std::vector<double> reg;
  for (std::size_t f = 0; f < 200; ++f) reg.push_back(report_->timing.seconds(f, 1));
  std::sort(reg.begin(), reg.end());
  EXPECT_EQ(j["stages"][1]["name"], "registration");
  EXPECT_DOUBLE_EQ(j["stages"][1]["median_s"].get<double>(), 0.5 * (reg[99] + reg[100]));
  EXPECT_DOUBLE_EQ(j["stages"][1]["max_s"].get<double>(), reg.back());
  EXPECT_EQ(j["stages"][2]["count"].get<std::size_t>(), 100u);  // tracking every other frame
  const std::string s = section(*html_, "timing");
  EXPECT_TRUE(contains(s, format_number(1e3 * j["stages"][1]["median_s"].get<double>())));
  EXPECT_TRUE(contains(s, format_number(1e3 * j["total"]["p95_s"].get<double>())));

  EXPECT_EQ((*summary_)["memory"]["peak_bytes"].get<std::size_t>(), 123456789u);
  EXPECT_TRUE(contains(section(*html_, "memory"), "123456789 bytes"));
  EXPECT_TRUE(contains(section(*html_, "memory"), format_number(123456789.0 / 1048576.0) + " MiB"));
  EXPECT_EQ((*summary_)["tables"][0]["rows"][0][1], "200");
  EXPECT_EQ((*summary_)["command_line"], "liotrack demo --out sample");
  EXPECT_EQ((*summary_)["version"], "v0.1.0-test");
  const std::string p = section(*html_, "provenance");
  EXPECT_TRUE(contains(p, "liotrack demo --out sample"));
  EXPECT_TRUE(contains(p, "voxel_size: 0.5"));
  EXPECT_TRUE(contains(p, "v0.1.0-test"));
  EXPECT_EQ((*summary_)["notes"][0], "Synthetic data for the report tests.");
}

TEST_F(SampleReport, PicturesExistAndAreNotBlank) {
  const auto& images = (*summary_)["images"];
  EXPECT_EQ(images.size(), 2u * 10u);  // 10 figures, PNG and SVG
  for (const auto& img : images) {
    const fs::path p = *dir_ / img.get<std::string>();
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    if (p.extension() == ".png") {
      const auto [ink, colours] = png_content(p);
      EXPECT_GT(ink, 0.02) << p;       // axes alone are under 1 %; data adds more
      EXPECT_GT(colours, 10u) << p;
      EXPECT_TRUE(contains(*html_, "src=\"" + img.get<std::string>() + "\"")) << p;
    } else {
      EXPECT_TRUE(contains(read_text(p), "<svg")) << p;
    }
  }
}

TEST_F(SampleReport, ViewerDataDecodesToTheInput) {
  ASSERT_TRUE(fs::is_regular_file(*dir_ / "viewer.html"));
  EXPECT_EQ(read_text(*dir_ / "liotrack_viewer.js"), "// viewer\n");
  const std::string page = read_text(*dir_ / "viewer.html");
  EXPECT_TRUE(contains(page, "<script src=\"viewer_data.js\"></script>"));
  EXPECT_TRUE(contains(page, "<script src=\"liotrack_viewer.js\"></script>"));
  EXPECT_FALSE(contains(page, "http"));  // nothing from the network
  EXPECT_FALSE(contains(*html_, "http"));
  const json v = viewer_data(*dir_);
  const Vec3 origin(v["origin"][0], v["origin"][1], v["origin"][2]);
  EXPECT_EQ(origin, (*report_->trajectory.estimate)[0].T_world_body.translation());
  // Trajectory: every pose, relative to the origin, in float32.
  const auto est = floats(v["trajectories"][0]["positions"]);
  ASSERT_EQ(est.size(), 3u * 200u);
  for (std::size_t i = 0; i < 200; i += 37) {
    const Vec3 p = (*report_->trajectory.estimate)[i].T_world_body.translation() - origin;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(est[3 * i + k], p[k], 1e-5);
  }
  // Boxes of frame 42 (id 3 paused): ids, centres within 1 mm.
  const json& f42 = v["frames"]["boxes"][42];
  ASSERT_EQ(f42.size(), 4u);
  for (std::size_t b = 0; b < 4; ++b) {
    const Object3D& o = report_->tracking.tracks[42][b];
    EXPECT_EQ(f42[b][0].get<int>(), o.id);
    EXPECT_NEAR(f42[b][2].get<double>(), o.box.center.x() - origin.x(), 1e-3);
    EXPECT_NEAR(f42[b][5].get<double>(), o.box.size.x(), 1e-3);
  }
  EXPECT_EQ(v["frames"]["t"][42].get<double>(), report_->tracking.frame_times[42]);
  EXPECT_EQ(v["frames"]["ego"][42].get<int>(), 42);
  // Colours agree with the index map.
  EXPECT_EQ(v["ids"]["3"], (*summary_)["tracking"]["index_map"][2]["color"]);
  // Maps: decimated to 0.2 m voxels, dynamic points kept apart; the after-map has none.
  ASSERT_EQ(v["maps"].size(), 2u);
  EXPECT_EQ(v["maps"][0]["key"], "after");
  const auto before_dyn = unbase64(v["maps"][1]["dynamic"]);
  const std::size_t n_before = v["maps"][1]["count"];
  EXPECT_EQ(before_dyn.size(), n_before);
  EXPECT_EQ(floats(v["maps"][1]["positions"]).size(), 3 * n_before);
  EXPECT_GT(std::count(before_dyn.begin(), before_dyn.end(), 1), 100);
  const auto after_dyn = unbase64(v["maps"][0]["dynamic"]);
  EXPECT_EQ(std::count(after_dyn.begin(), after_dyn.end(), 1), 0);
  EXPECT_EQ((*summary_)["viewer"]["included"], true);
  EXPECT_EQ((*summary_)["viewer"]["boxes"].get<std::size_t>(), 995u);
}

TEST(ReportWriter, WithoutOptionalDataIsStillValid) {
  const auto dir = liotrack::testing::temp_dir();
  RunReport r;
  r.title = "empty <run> & \"quotes\"";
  write_report(r, dir, test_config(dir));
  const std::string html = read_text(dir / "index.html");
  const json s = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(s["sections"], json({"provenance"}));
  EXPECT_TRUE(s["images"].empty());
  EXPECT_TRUE(contains(html, "<title>empty &lt;run&gt; &amp; &quot;quotes&quot;</title>"));
  EXPECT_FALSE(contains(html, "<run>"));
  EXPECT_FALSE(contains(html, "id=\"trajectory\""));
  EXPECT_FALSE(contains(html, "viewer.html"));
  EXPECT_FALSE(fs::exists(dir / "viewer.html"));  // nothing to view
  EXPECT_TRUE(contains(html, "</html>"));
}

TEST(ReportWriter, OnlyTimingGivesOnlyTimingSections) {
  const auto dir = liotrack::testing::temp_dir();
  RunReport r;
  r.timing.add(0, "a", 0.001);
  write_report(r, dir, test_config(dir));
  const json s = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(s["sections"], json({"timing", "provenance"}));
  EXPECT_EQ(s["images"], json({"img/timing.png", "img/timing.svg"}));
}

TEST(ReportWriter, WithoutViewerScriptSaysSo) {
  const auto dir = liotrack::testing::temp_dir();
  RunReport r = testing::make_sample_report(30);
  ReportConfig c;
  c.viewer_script = "";
  c.svg = false;
  write_report(r, dir, test_config(dir));  // first with a viewer ...
  ASSERT_TRUE(fs::exists(dir / "viewer.html"));
  std::vector<std::string> warnings;
  write_report(r, dir, c, [&](const std::string& w) { warnings.push_back(w); });  // ... then without
  const json s = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(s["viewer"]["included"], false);
  EXPECT_TRUE(contains(s["viewer"]["reason"], "npm"));
  EXPECT_FALSE(fs::exists(dir / "viewer.html"));  // the stale viewer is gone
  EXPECT_FALSE(fs::exists(dir / "viewer_data.js"));
  const std::string v = section(read_text(dir / "index.html"), "viewer");
  EXPECT_TRUE(contains(v, "not included"));
  ASSERT_EQ(warnings.size(), 1u);
  for (const auto& img : s["images"]) EXPECT_EQ(fs::path(img.get<std::string>()).extension(), ".png");

  c.viewer_script = (dir / "missing.js").string();
  write_report(r, dir, c);
  EXPECT_TRUE(contains(json::parse(read_text(dir / "summary.json"))["viewer"]["reason"], "missing.js"));
}

TEST(ReportWriter, NonFiniteDataIsSkippedWithANote) {
  const auto dir = liotrack::testing::temp_dir();
  RunReport r = testing::make_sample_report(20);
  r.tracking.tracks[3][0].box.center.x() = std::nan("");
  r.tracking.tracks[4][1].id = -1;
  r.map.before->points[5] = Vec3(std::nan(""), 0, 0);
  r.obstacles.obstacles[0].samples[3].width = std::numeric_limits<double>::infinity();
  std::vector<std::string> warnings;
  write_report(r, dir, test_config(dir), [&](const std::string& w) { warnings.push_back(w); });
  const json s = json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(s["tracking"]["skipped_boxes"].get<std::size_t>(), 2u);
  EXPECT_EQ(s["viewer"]["skipped_boxes"].get<std::size_t>(), 2u);
  EXPECT_EQ(s["viewer"]["boxes"].get<std::size_t>(), 5u * 20u - 2u);
  EXPECT_EQ(warnings.size(), 2u);  // index map and viewer
  EXPECT_EQ(s["notes"].size(), 3u);  // the sample's note and the two skips
  double wmax = 0;
  for (const auto& x : r.obstacles.obstacles[0].samples) {
    if (std::isfinite(x.width)) wmax = std::max(wmax, x.width);
  }
  EXPECT_EQ(s["obstacles"]["obstacles"][0]["width"]["max"].get<double>(), wmax);
}

TEST(ReportWriter, InconsistentDataAndBadConfigThrowNamingTheField) {
  const auto dir = liotrack::testing::temp_dir();
  RunReport r;
  r.tracking.tracks.resize(3);
  r.tracking.frame_times = {0.0, 0.1};
  try {
    write_report(r, dir);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "tracking.frame_times")) << e.what();
  }
  r.tracking.frame_times = {0.0, 0.2, 0.1};
  EXPECT_THROW(write_report(r, dir), std::invalid_argument);
  RunReport t;
  t.tables.push_back({"x", {"a", "b"}, {{"1", "2"}, {"3"}}});
  try {
    write_report(t, dir);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "tables[0].rows[1]")) << e.what();
  }
  ReportConfig c;
  c.viewer_voxel = 0.0;
  try {
    write_report(RunReport{}, dir, c);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "viewer_voxel");
  }
  c = ReportConfig{};
  c.figure_width = 10;
  EXPECT_THROW(write_report(RunReport{}, dir, c), ConfigError);
}

TEST(ReportWriter, WriteFailureThrowsWithThePath) {
  const auto dir = liotrack::testing::temp_dir();
  const fs::path file = liotrack::testing::write_file(dir / "a_file", "x");
  try {
    write_report(RunReport{}, file / "report");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (file / "report").string())) << e.what();
  }
  // index.html is a folder: the file cannot be written.
  fs::create_directories(dir / "r" / "index.html");
  try {
    write_report(RunReport{}, dir / "r");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), (dir / "r" / "index.html").string())) << e.what();
  }
  // A figure that cannot be written: img is a file.
  fs::create_directories(dir / "s");
  liotrack::testing::write_file(dir / "s" / "img", "x");
  RunReport t;
  t.timing.add(0, "a", 0.1);
  EXPECT_THROW(write_report(t, dir / "s"), std::runtime_error);
}

}  // namespace
}  // namespace liotrack::report
