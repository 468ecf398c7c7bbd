#pragma once
// Robot nodes: robot.Robot over the sim, tcp and serial backends.
namespace visatec {
class Registry;
void register_robot_nodes(Registry& registry);
}  // namespace visatec
