// A plugin that names its own value type "pose", which the engine already
// registers for visatec::Pose: loading it must fail and name both libraries,
// never cast one type's values to the other.
#include "visatec/engine/plugin.hpp"

namespace type_collision {
struct Pose {
  float x = 0;
};
}  // namespace type_collision

VISATEC_VALUE_TYPE(type_collision::Pose, "pose");

VISATEC_PLUGIN(registry) { registry.add_type<type_collision::Pose>("a pose of another shape"); }
