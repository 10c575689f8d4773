#include "liotrack/eval/mot_metrics.hpp"

namespace liotrack {

MotResult evaluate_mot(std::span<const MotSequence> sequences, const MotConfig& config,
                       const WarningSink& warnings) {
  config.validate();
  MotResult r;
  for (const auto& name : config.classes) {
    ClassMotResult c;
    c.cls = *class_from_string(name);
    c.clear = evaluate_clear_mot(sequences, c.cls, config, warnings);
    c.trackeval = evaluate_trackeval(sequences, c.cls, config, {});  // same warnings as above
    if (config.amota) c.amota = evaluate_amota(sequences, c.cls, config, 40, {});
    r.classes.push_back(std::move(c));
  }
  return r;
}

}  // namespace liotrack
