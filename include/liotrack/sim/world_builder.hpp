#pragma once
// Builds the world of a scenario: scene geometry, road users and the ego trajectory, all from
// the scenario seed (streams "scene", "traffic", "ego"). See docs/simulator.md for the scenes.

#include "liotrack/sim/scenario_config.hpp"
#include "liotrack/sim/world.hpp"

namespace liotrack {

/// Throws ConfigError for an invalid configuration.
[[nodiscard]] World build_world(const ScenarioConfig& config);

}  // namespace liotrack
