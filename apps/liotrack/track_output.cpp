#include "track_output.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/report/index_map.hpp"
#include "table.hpp"

namespace liotrack::cli {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::ofstream open_out(const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write the file");
  return out;
}

const Object3D* find_id(const std::vector<Object3D>& objects, int id) {
  for (const Object3D& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

}  // namespace

std::size_t write_tracks_kitti(const fs::path& path, const TrackRun& run, const Camera& camera) {
  std::vector<KittiLabel> labels;
  for (const auto& frame : run.tracks_lidar) {
    for (const Object3D& o : frame) {
      if (!o.image_box) continue;
      labels.push_back(object_to_kitti_label(o, camera, true));
    }
  }
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  write_kitti_labels(path, labels);
  return labels.size();
}

void write_tracks_csv(const fs::path& path, const TrackInput& input, const TrackRun& run) {
  std::ofstream out = open_out(path);
  out << "frame,t,id,class,score,x,y,z,l,w,h,yaw,vx,vy,vz,x_world,y_world,z_world,yaw_world,vx_world,vy_world,"
         "vz_world,x1,y1,x2,y2\n";
  for (std::size_t f = 0; f < run.tracks_lidar.size(); ++f) {
    for (const Object3D& o : run.tracks_lidar[f]) {
      const Box3& b = o.box;
      out << f << ',' << num(input.stamps[f]) << ',' << o.id << ',' << to_string(o.cls) << ',' << num(o.score);
      for (const double v : {b.center.x(), b.center.y(), b.center.z(), b.size.x(), b.size.y(), b.size.z(), b.yaw,
                             o.velocity.x(), o.velocity.y(), o.velocity.z()}) {
        out << ',' << num(v);
      }
      const Object3D* w = run.world_frame ? find_id(run.tracks_world[f], o.id) : nullptr;
      if (w) {
        for (const double v : {w->box.center.x(), w->box.center.y(), w->box.center.z(), w->box.yaw, w->velocity.x(),
                               w->velocity.y(), w->velocity.z()}) {
          out << ',' << num(v);
        }
      } else {
        out << ",,,,,,,";
      }
      if (o.image_box) {
        out << ',' << num(o.image_box->x1) << ',' << num(o.image_box->y1) << ',' << num(o.image_box->x2) << ','
            << num(o.image_box->y2);
      } else {
        out << ",,,,";
      }
      out << '\n';
    }
  }
  if (!out) throw InputError(path.string(), "cannot write the file");
}

void write_index_map(const fs::path& stem, const TrackInput& input, const TrackRun& run, int width_px,
                     int height_px) {
  std::vector<Vec2> ego;
  if (run.world_frame) {
    for (const auto& T : input.T_world_lidar) {
      if (T) ego.push_back(T->translation().head<2>());
    }
  }
  const report::IndexMap map = report::build_index_map(run.tracks_world);
  const report::Figure fig = report::index_map_figure(map, ego);
  if (stem.has_parent_path()) fs::create_directories(stem.parent_path());
  fig.save(fs::path(stem.string() + ".png"), width_px, height_px);
  fig.save(fs::path(stem.string() + ".svg"), width_px, height_px);
}

FlatMetrics flat_metrics(const ResultRow& row) {
  FlatMetrics m;
  if (row.mot) {
    flatten(*row.mot, "mot", m);
    for (const ClassMotResult& c : row.mot->classes) {
      if (!c.amota) continue;  // AB3DMOT prints the CLEAR pass of its best threshold
      std::string cls(to_string(c.cls));
      std::transform(cls.begin(), cls.end(), cls.begin(), [](unsigned char ch) { return std::tolower(ch); });
      m.push_back({"mot." + cls + ".amota.best_mota", c.amota->best_mota});
      m.push_back({"mot." + cls + ".amota.best_threshold", c.amota->best_threshold});
    }
  }
  flatten(row.reference_free, "rf", m);
  return m;
}

namespace {

struct Cells {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string idsw(std::size_t n) { return std::to_string(n); }

Cells mot_cells(const std::vector<ResultRow>& rows) {
  Cells c;
  c.header = {"sequence", "method", "class", "GT", "HOTA", "MOTA", "IDSW", "Frag", "IDF1", "sAMOTA"};
  for (const ResultRow& r : rows) {
    if (!r.mot) continue;
    for (const ClassSummary& s : summarize(*r.mot)) {
      c.rows.push_back({r.sequence, r.method, s.cls, std::to_string(s.gt_objects), fmt_pct(s.hota),
                        fmt_pct(s.mota), idsw(s.id_switches), std::to_string(s.fragmentations), fmt_pct(s.idf1),
                        fmt_pct(s.samota)});
    }
  }
  return c;
}

Cells rf_cells(const std::vector<ResultRow>& rows) {
  Cells c;
  c.header = {"sequence", "method", "tracks", "avg length", "match ratio", "frag rate", "jump rate",
              "size instab.", "frames/s"};
  for (const ResultRow& r : rows) {
    const ReferenceFreeResult& f = r.reference_free;
    const double fps = r.seconds > 0.0 ? static_cast<double>(r.frames) / r.seconds : std::nan("");
    c.rows.push_back({r.sequence, r.method, std::to_string(f.tracks), fmt_num(f.average_track_length, 1),
                      fmt_num(f.match_ratio, 3), fmt_num(f.fragmentation_rate, 3), fmt_num(f.jump_rate, 4),
                      fmt_num(f.size_instability, 4), fmt_num(fps, 0)});
  }
  return c;
}

std::string markdown(const Cells& c) {
  std::string s = "|";
  for (const auto& h : c.header) s += " " + h + " |";
  s += "\n|";
  for (std::size_t i = 0; i < c.header.size(); ++i) s += i < 3 ? "---|" : "---:|";
  s += "\n";
  for (const auto& row : c.rows) {
    s += "|";
    for (const auto& cell : row) s += " " + cell + " |";
    s += "\n";
  }
  return s;
}

}  // namespace

std::string render_text(const std::vector<ResultRow>& rows) {
  std::string out;
  const Cells mot = mot_cells(rows);
  if (!mot.rows.empty()) out += TextTable{mot.header, mot.rows}.render();
  const Cells rf = rf_cells(rows);
  out += TextTable{rf.header, rf.rows}.render();
  return out;
}

std::string render_markdown(const std::vector<ResultRow>& rows, const std::string& title) {
  std::string out = "# " + title + "\n\n";
  const Cells mot = mot_cells(rows);
  if (!mot.rows.empty()) {
    out += "MOT metrics (HOTA, IDF1: TrackEval; MOTA, IDSW, Frag: KITTI devkit; sAMOTA: AB3DMOT), %:\n\n" +
           markdown(mot) + "\n";
  }
  out += "Reference-free metrics (seed 000, Table III; docs/metrics.md), tracking frame:\n\n" +
         markdown(rf_cells(rows));
  return out;
}

std::string render_json(const std::vector<ResultRow>& rows) {
  nlohmann::ordered_json j;
  j["rows"] = nlohmann::ordered_json::array();
  const auto to_obj = [](const FlatMetrics& m, const std::string& prefix) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (const NamedValue& v : m) {
      if (v.name.rfind(prefix, 0) != 0) continue;
      const std::string key = v.name.substr(prefix.size());
      if (std::isfinite(v.value)) o[key] = v.value;
      else o[key] = nullptr;
    }
    return o;
  };
  for (const ResultRow& r : rows) {
    const FlatMetrics m = flat_metrics(r);
    nlohmann::ordered_json row;
    row["sequence"] = r.sequence;
    row["method"] = r.method;
    row["frames"] = r.frames;
    row["seconds"] = r.seconds;
    row["mot"] = r.mot ? to_obj(m, "mot.") : nlohmann::ordered_json(nullptr);
    row["reference_free"] = to_obj(m, "rf.");
    j["rows"].push_back(row);
  }
  return j.dump(1) + "\n";
}

}  // namespace liotrack::cli
