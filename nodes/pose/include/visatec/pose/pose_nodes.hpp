#pragma once
// Pose estimation nodes: pose.Moments2D, pose.WriteJson, pose.Overlay, pose.LogPolar, pose.TwoD, pose.Tensor.
namespace visatec {
class Registry;
void register_pose_nodes(Registry& registry);
}  // namespace visatec
