#pragma once
// The simulator as a Dataset: frames served from memory, either from a rendered
// SimulatedSequence or rendered on demand by a Simulator (no disk I/O either way), so that
// tests and `liotrack demo` run the pipeline on simulated data exactly as on a recording.

#include <memory>

#include "liotrack/io/dataset.hpp"
#include "liotrack/sim/simulator.hpp"

namespace liotrack {

class SimDataset : public Dataset {
 public:
  /// Serves the frames of a rendered sequence.
  explicit SimDataset(SimulatedSequence sequence);
  /// Renders each requested frame with the simulator (nothing is cached).
  explicit SimDataset(std::shared_ptr<const Simulator> simulator);

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calibration_; }
  /// Throws std::out_of_range for i >= size().
  [[nodiscard]] Frame frame(std::size_t i) const override;

  /// The rendered sequence (nullptr when streaming from a simulator).
  [[nodiscard]] const SimulatedSequence* sequence() const { return sequence_.get(); }
  /// The simulator (nullptr when serving a rendered sequence).
  [[nodiscard]] const Simulator* simulator() const { return simulator_.get(); }

 private:
  std::unique_ptr<const SimulatedSequence> sequence_;
  std::shared_ptr<const Simulator> simulator_;
  DatasetInfo info_;
  Calibration calibration_;
};

}  // namespace liotrack
