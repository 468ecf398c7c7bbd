#include "visatec/knowledge/knowledge_nodes.hpp"

#include "knowledge_nodes.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

void register_knowledge_nodes(Registry& registry) {
  add_knowledge_train_node(registry);
  add_knowledge_estimate_node(registry);
}

}  // namespace visatec
