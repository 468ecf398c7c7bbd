#pragma once
// The calibration area's node registrations, one a node type.

namespace visatec {
class Registry;
void add_camera_node(Registry& registry);
void add_hand_eye_node(Registry& registry);

}  // namespace visatec
