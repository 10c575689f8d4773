#include "liotrack/eval/flat_metrics.hpp"

#include <cctype>
#include <charconv>
#include <initializer_list>
#include <utility>
#include <cmath>
#include <string>

namespace liotrack {
namespace {

std::string key(std::string_view prefix, std::string_view name) {
  std::string k(prefix);
  if (!k.empty()) k += '.';
  k += name;
  return k;
}

void add(FlatMetrics& out, std::string_view prefix, std::string_view name, double v) {
  out.push_back({key(prefix, name), v});
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

void flatten(const ErrorStats& s, std::string_view prefix, FlatMetrics& out) {
  add(out, prefix, "rmse", s.rmse);
  add(out, prefix, "mean", s.mean);
  add(out, prefix, "median", s.median);
  add(out, prefix, "std", s.std);
  add(out, prefix, "min", s.min);
  add(out, prefix, "max", s.max);
  add(out, prefix, "sse", s.sse);
  add(out, prefix, "count", static_cast<double>(s.count));
}

void flatten(const ApeResult& r, std::string_view prefix, FlatMetrics& out) {
  flatten(r.translation, key(prefix, "translation_m"), out);
  flatten(r.rotation, key(prefix, "rotation_deg"), out);
  add(out, prefix, "scale", r.alignment.scale);
  add(out, prefix, "reference_extent_m.0", r.alignment.reference_extent[0]);
  add(out, prefix, "reference_extent_m.1", r.alignment.reference_extent[1]);
  add(out, prefix, "reference_extent_m.2", r.alignment.reference_extent[2]);
  add(out, prefix, "rotation_determined", r.alignment.rotation_determined ? 1.0 : 0.0);
  add(out, prefix, "unmatched_ref", static_cast<double>(r.unmatched_ref));
  add(out, prefix, "unmatched_est", static_cast<double>(r.unmatched_est));
}

void flatten(const RpeResult& r, std::string_view prefix, FlatMetrics& out) {
  flatten(r.translation, key(prefix, "translation_m"), out);
  flatten(r.rotation, key(prefix, "rotation_deg"), out);
  add(out, prefix, "pairs", static_cast<double>(r.pairs.size()));
  add(out, prefix, "unmatched_ref", static_cast<double>(r.unmatched_ref));
  add(out, prefix, "unmatched_est", static_cast<double>(r.unmatched_est));
}

void flatten(const EndDriftResult& r, std::string_view prefix, FlatMetrics& out) {
  add(out, prefix, "translation_m", r.translation);
  add(out, prefix, "rotation_deg", r.rotation);
  add(out, prefix, "path_length_m", r.path_length);
  add(out, prefix, "percent", r.percent);
}

void flatten(const KittiOdometryResult& r, std::string_view prefix, FlatMetrics& out) {
  add(out, prefix, "translation_percent", r.translation_percent);
  add(out, prefix, "rotation_deg_per_m", r.rotation_deg_per_m);
  add(out, prefix, "segments", static_cast<double>(r.segments.size()));
  add(out, prefix, "path_length_m", r.path_length);
  for (const auto& l : r.per_length) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof(buf), l.length);
    const std::string p = key(prefix, "length_" + std::string(buf, res.ptr));
    add(out, p, "translation_percent", l.translation_percent);
    add(out, p, "rotation_deg_per_m", l.rotation_deg_per_m);
    add(out, p, "segments", static_cast<double>(l.count));
  }
}

void flatten(const MotResult& r, std::string_view prefix, FlatMetrics& out) {
  for (const auto& c : r.classes) {
    const std::string p = key(prefix, lower(to_string(c.cls)));
    const ClearMotResult& k = c.clear;
    const std::string pk = key(p, "clear");
    for (const auto& [n, v] :
         std::initializer_list<std::pair<const char*, double>>{
             {"mota", k.mota}, {"motp", k.motp}, {"moda", k.moda}, {"modp", k.modp},
             {"motal", k.motal}, {"precision", k.precision}, {"recall", k.recall}, {"f1", k.f1},
             {"far", k.false_alarm_rate}, {"mt", k.mt_ratio}, {"pt", k.pt_ratio}, {"ml", k.ml_ratio},
             {"tp", static_cast<double>(k.tp)}, {"fp", static_cast<double>(k.fp)},
             {"fn", static_cast<double>(k.fn)}, {"id_switches", static_cast<double>(k.id_switches)},
             {"fragmentations", static_cast<double>(k.fragmentations)},
             {"ignored_tp", static_cast<double>(k.ignored_tp)},
             {"ignored_fn", static_cast<double>(k.ignored_fn)},
             {"ignored_tracks", static_cast<double>(k.ignored_tracks)},
             {"gt_objects", static_cast<double>(k.gt_objects)},
             {"gt_trajectories", static_cast<double>(k.gt_trajectories)}}) {
      add(out, pk, n, v);
    }
    const HotaResult& h = c.trackeval.hota;
    const std::string ph = key(p, "hota");
    for (const auto& [n, v] : std::initializer_list<std::pair<const char*, double>>{
             {"hota", h.hota}, {"deta", h.deta}, {"assa", h.assa}, {"loca", h.loca},
             {"detre", h.detre}, {"detpr", h.detpr}, {"assre", h.assre}, {"asspr", h.asspr},
             {"hota0", h.hota0}, {"loca0", h.loca0}, {"hota_loca0", h.hota_loca0}}) {
      add(out, ph, n, v);
    }
    const IdentityResult& id = c.trackeval.identity;
    const std::string pi = key(p, "identity");
    add(out, pi, "idf1", id.idf1);
    add(out, pi, "idp", id.idp);
    add(out, pi, "idr", id.idr);
    add(out, pi, "idtp", static_cast<double>(id.idtp));
    add(out, pi, "idfp", static_cast<double>(id.idfp));
    add(out, pi, "idfn", static_cast<double>(id.idfn));
    const TrackEvalClearResult& te = c.trackeval.clear;
    const std::string pt = key(p, "trackeval_clear");
    add(out, pt, "mota", te.mota);
    add(out, pt, "motp", te.motp);
    add(out, pt, "id_switches", static_cast<double>(te.id_switches));
    add(out, pt, "fragmentations", static_cast<double>(te.fragmentations));
    if (c.amota) {
      const std::string pa = key(p, "amota");
      add(out, pa, "samota", c.amota->samota);
      add(out, pa, "amota", c.amota->amota);
      add(out, pa, "amotp", c.amota->amotp);
    }
  }
}

void flatten(const ReferenceFreeResult& r, std::string_view prefix, FlatMetrics& out) {
  add(out, prefix, "average_track_length", r.average_track_length);
  add(out, prefix, "match_ratio", r.match_ratio);
  add(out, prefix, "fragmentation_rate", r.fragmentation_rate);
  add(out, prefix, "jump_rate", r.jump_rate);
  add(out, prefix, "size_instability", r.size_instability);
  add(out, prefix, "tracks", static_cast<double>(r.tracks));
}

void flatten(const MapCleaningResult& r, std::string_view prefix, FlatMetrics& out) {
  add(out, prefix, "preservation_rate", r.preservation_rate);
  add(out, prefix, "rejection_rate", r.rejection_rate);
  add(out, prefix, "static_total", static_cast<double>(r.static_total));
  add(out, prefix, "static_kept", static_cast<double>(r.static_kept));
  add(out, prefix, "dynamic_total", static_cast<double>(r.dynamic_total));
  add(out, prefix, "dynamic_removed", static_cast<double>(r.dynamic_removed));
}

std::string to_json(const FlatMetrics& metrics) {
  std::string s = "{";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    if (i > 0) s += ", ";
    s += '"';
    for (const char c : metrics[i].name) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    s += "\": ";
    const double v = metrics[i].value;
    if (!std::isfinite(v)) {
      s += "null";
    } else {
      char buf[32];
      const auto res = std::to_chars(buf, buf + sizeof(buf), v);
      s.append(buf, res.ptr);
    }
  }
  s += "}";
  return s;
}

}  // namespace liotrack
