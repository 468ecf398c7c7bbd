#include "visatec/engine/registry.hpp"
#include "visatec/features/detail/registration.hpp"

namespace visatec::detail {
void register_tensor_feature_nodes(Registry& /*registry*/) {}
}  // namespace visatec::detail
