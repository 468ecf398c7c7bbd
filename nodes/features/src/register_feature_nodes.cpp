#include "visatec/engine/registry.hpp"
#include "visatec/features/detail/registration.hpp"
#include "visatec/features/feature_nodes.hpp"

namespace visatec {
void register_feature_nodes(Registry& registry) {
  detail::register_tensor_feature_nodes(registry);
  detail::register_point_feature_nodes(registry);
}
}  // namespace visatec
