#include "liotrack/sim/sim_dataset.hpp"

#include <stdexcept>
#include <string>

namespace liotrack {

SimDataset::SimDataset(SimulatedSequence sequence)
    : sequence_(std::make_unique<const SimulatedSequence>(std::move(sequence))),
      info_(sequence_->info),
      calibration_(sequence_->calibration) {
  info_.num_frames = sequence_->frames.size();
}

SimDataset::SimDataset(std::shared_ptr<const Simulator> simulator) : simulator_(std::move(simulator)) {
  if (!simulator_) throw std::invalid_argument("SimDataset: null simulator");
  info_ = simulator_->info();
  calibration_ = simulator_->calibration();
}

Frame SimDataset::frame(std::size_t i) const {
  if (i >= info_.num_frames) {
    throw std::out_of_range("SimDataset::frame: index " + std::to_string(i) + " >= " + std::to_string(info_.num_frames));
  }
  return sequence_ ? sequence_->frames[i] : simulator_->frame(i);
}

}  // namespace liotrack
