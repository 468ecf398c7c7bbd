#pragma once
// The pose node types kept one per file (pose.Moments2D lives in pose_nodes.cpp).
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/node.hpp"

namespace visatec {
class Registry;
void add_hypotheses_write_json_node(Registry& registry);
void add_hypotheses_overlay_node(Registry& registry);
}  // namespace visatec
