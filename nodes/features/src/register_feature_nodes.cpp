#include "visatec/engine/registry.hpp"
#include "visatec/features/feature_nodes.hpp"

namespace visatec {
void register_feature_nodes(Registry& /*registry*/) {}
}  // namespace visatec
