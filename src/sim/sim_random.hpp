#pragma once
// Seeds of the simulator's random streams (private to src/sim). Every stream (scene,
// traffic, ego, lidar, imu, gnss, camera, detector) gets its own std::mt19937_64 seeded from
// the scenario seed and the stream's name, so that changing one sensor does not change the
// others; per-frame and per-column generators add their index.

#include <cstdint>
#include <string_view>

namespace liotrack {

inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Seed of a sub-stream (e.g. frame or column index) of a stream seed.
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t index) {
  return splitmix(seed ^ splitmix(index + 0x632BE59BD9B4E019ULL));
}

/// Seed of a named stream of the scenario seed (FNV-1a of the name, mixed).
inline std::uint64_t stream_seed(std::uint64_t seed, std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ULL;
  return splitmix(seed ^ h);
}

}  // namespace liotrack
