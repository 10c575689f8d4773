#include "liotrack/sim/world_builder.hpp"

#include "builder.hpp"

namespace liotrack {

World build_world(const ScenarioConfig& config) {
  config.validate();
  World world;
  world.name = std::string(to_string(config.scene));
  sim_detail::Builder b(config, world);
  switch (config.scene) {
    case SceneKind::Urban: sim_detail::build_urban(b, false); break;
    case SceneKind::Intersection: sim_detail::build_urban(b, true); break;
    case SceneKind::Highway: sim_detail::build_highway(b); break;
    case SceneKind::Harbour: sim_detail::build_harbour(b); break;
  }
  // The ego platform around the LiDAR (LiDAR frame): for a car, the roof 0.3 m below the
  // sensor, reaching 0.78 m ahead, 0.98 m behind and 0.6 m to the sides. This is the shadow
  // measured in the KITTI sweep 0000/000000: the nearest ground return is 4.5 m ahead (beams
  // below -21 deg blocked), 5.7 m behind (below -17 deg), and 3.9 m at the sides (the lowest
  // beam, unblocked). A vessel: its hull below the sensor.
  const double h = config.mount_height;
  if (config.scene == SceneKind::Harbour) {
    world.self_occlusion.push_back(Box3{Vec3(0.0, 0.0, -h + 0.5 * (h - 1.0)), Vec3(6.0, 3.0, h - 1.0), 0.0});
  } else {
    const double roof = std::max(0.3, h - 0.3);
    world.self_occlusion.push_back(Box3{Vec3(-0.1, 0.0, -h + 0.5 * roof), Vec3(1.76, 1.2, roof), 0.0});
  }
  return world;
}

}  // namespace liotrack
