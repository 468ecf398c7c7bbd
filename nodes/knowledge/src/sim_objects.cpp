#include "visatec/knowledge/sim_objects.hpp"

namespace visatec::knowledge {

const std::vector<SimObject>& sim_objects() {
  static const std::vector<SimObject> objects = {
      {"power_socket", 1, "the red plastic socket with two outlets (seed 6.2.3, \"socket\")"},
      {"motor_housing", 2, "the cast motor housing (seed 6.2.3, \"bug\")"},
      {"milk_carton", 3, "the milk carton (seed 6.3.2)"},
  };
  return objects;
}

const SimObject* find_sim_object(const std::string& name) {
  for (const auto& o : sim_objects())
    if (o.name == name) return &o;
  return nullptr;
}

const std::vector<SimBackground>& sim_backgrounds() {
  static const std::vector<SimBackground> backgrounds = {
      {"black_velvet", 1}, {"conveyor_belt", 2}, {"calibration_plate", 3}, {"cardboard_tape", 4}};
  return backgrounds;
}

const SimBackground* find_sim_background(const std::string& name) {
  for (const auto& b : sim_backgrounds())
    if (b.name == name) return &b;
  return nullptr;
}

}  // namespace visatec::knowledge
