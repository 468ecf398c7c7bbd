#pragma once
// Feature extractor nodes (features.*, keypoints.*).
namespace visatec {
class Registry;
void register_feature_nodes(Registry& registry);
}  // namespace visatec
