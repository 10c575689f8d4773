#pragma once
// Wall-clock time per pipeline stage per sweep, as a pipeline records it, and the summary the
// report shows (median, p95, mean, max per stage and for the whole sweep).
//
//   TimingLog log;
//   Stopwatch sw;
//   ... deskew ...;   log.add(frame, "deskew", sw.lap());
//   ... register ...; log.add(frame, "registration", sw.lap());

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace liotrack::report {

class TimingLog {
 public:
  /// Adds `seconds` to stage `stage` of frame `frame` (a stage timed twice in one frame is
  /// summed). Frames and stages are created on first use. Throws std::invalid_argument for
  /// an empty stage name or a negative or non-finite time.
  void add(std::size_t frame, const std::string& stage, double seconds);

  /// Stage names in the order they were first added.
  [[nodiscard]] const std::vector<std::string>& stages() const { return stages_; }
  [[nodiscard]] std::size_t frames() const { return seconds_.size(); }
  [[nodiscard]] bool empty() const { return seconds_.empty(); }
  /// s, of stage s in frame f; NaN when the stage did not run in that frame.
  [[nodiscard]] double seconds(std::size_t frame, std::size_t stage) const;
  /// s, sum over the stages that ran in frame f (0 when none).
  [[nodiscard]] double frame_total(std::size_t frame) const;

 private:
  std::vector<std::string> stages_;
  std::vector<std::vector<double>> seconds_;  ///< [frame][stage], NaN = not run
};

/// Statistics of one stage over the frames in which it ran.
struct StageStats {
  std::string name;
  std::size_t count = 0;  ///< frames in which the stage ran
  double median = 0.0;    ///< s
  double p95 = 0.0;       ///< s, 95th percentile (linear interpolation, numpy's default)
  double mean = 0.0;      ///< s
  double max = 0.0;       ///< s
  double total = 0.0;     ///< s, sum over the frames
};

struct TimingSummary {
  std::vector<StageStats> stages;  ///< in the order of TimingLog::stages()
  StageStats per_frame;            ///< of frame_total() over every frame, named "total"
};

[[nodiscard]] TimingSummary summarize(const TimingLog& log);

/// The q-quantile (q in [0, 1]) of `values` by linear interpolation between the sorted values
/// at rank q (n - 1) (numpy.percentile, method "linear"). Throws std::invalid_argument for an
/// empty input, a non-finite value or q outside [0, 1].
[[nodiscard]] double quantile(std::span<const double> values, double q);

}  // namespace liotrack::report
