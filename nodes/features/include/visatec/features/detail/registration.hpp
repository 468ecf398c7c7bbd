#pragma once
// Internal split of register_feature_nodes() so that the tensor features
// (orientation tensor, scene tensor, doublets, keypoint output) and the point
// features (Harris, log-polar, invariants, structure multivector) register
// from their own files.
namespace visatec {
class Registry;
namespace detail {
void register_tensor_feature_nodes(Registry& registry);
void register_point_feature_nodes(Registry& registry);
}  // namespace detail
}  // namespace visatec
