#include "visatec/engine/registry.hpp"
#include "visatec/servo/search_and_center.hpp"
#include "visatec/servo/servo_nodes.hpp"

#include "servo_nodes.hpp"

namespace visatec {

void register_servo_nodes(Registry& registry) {
  registry.add_type<servo::ServoStatus>("one servo iteration: state, tool pose, estimate, image error");
  add_search_and_center_node(registry);
  add_log_node(registry);

}

}  // namespace visatec
