#include "visatec/demonstrator/demonstrator_nodes.hpp"

#include "demonstrator_nodes.hpp"
#include "visatec/demonstrator/supervisor.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

void register_demonstrator_nodes(Registry& registry) {
  registry.add_type<demonstrator::SupervisorStatus>(
      "one supervisor iteration: state, poses, best hypothesis, estimated and (in the sim) true errors");
  add_demonstrator_supervisor_node(registry);
  add_demonstrator_log_node(registry);
}

}  // namespace visatec
