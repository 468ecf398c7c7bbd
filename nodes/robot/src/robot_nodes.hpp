#pragma once
// The robot area's node registrations, one a node type.
namespace visatec {
class Registry;
void add_robot_node(Registry& registry);
void add_waypoints_node(Registry& registry);
}  // namespace visatec
