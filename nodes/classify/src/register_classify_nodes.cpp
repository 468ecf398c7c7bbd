#include "visatec/classify/classify_nodes.hpp"

#include "classify_nodes.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

void register_classify_nodes(Registry& registry) {
  add_train_node(registry);
  add_predict_node(registry);
}

}  // namespace visatec
