#pragma once
// Feature extractor nodes (features.*, keypoints.*).
namespace visatec {
class Registry;
void register_features_nodes(Registry& registry);
}  // namespace visatec
