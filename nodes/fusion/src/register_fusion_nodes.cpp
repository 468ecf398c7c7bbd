#include "visatec/fusion/fusion_nodes.hpp"

#include "fusion_nodes.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

void register_fusion_nodes(Registry& registry) { add_fusion_multi_cue_node(registry); }

}  // namespace visatec
