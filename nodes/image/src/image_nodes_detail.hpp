#pragma once
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/nodes/image_nodes.hpp"

namespace visatec::detail {
void register_image_io_nodes(Registry& registry);
void register_image_filter_nodes(Registry& registry);
}  // namespace visatec::detail
