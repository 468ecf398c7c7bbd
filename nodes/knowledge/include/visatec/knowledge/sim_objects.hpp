#pragma once
// The objects the simulator can show (sim/scenes/workplace.pov, its `Object`
// declaration), each trainable with its own id (the BOP obj_id).
#include <string>
#include <vector>

namespace visatec::knowledge {

struct SimObject {
  std::string name;  // "power_socket"
  int id = 0;        // obj_id in scene_gt.json, and workplace.pov's Object
  std::string doc;
};
const std::vector<SimObject>& sim_objects();
// nullptr when `name` is none of them.
const SimObject* find_sim_object(const std::string& name);

// workplace.pov's backgrounds by name (its `Background` declaration).
struct SimBackground {
  std::string name;  // "black_velvet"
  int id = 0;
};
const std::vector<SimBackground>& sim_backgrounds();
const SimBackground* find_sim_background(const std::string& name);

}  // namespace visatec::knowledge
