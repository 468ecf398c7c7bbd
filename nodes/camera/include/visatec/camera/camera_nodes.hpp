#pragma once
// Camera nodes: camera.Sim (POV-Ray).
namespace visatec {
class Registry;
void register_camera_nodes(Registry& registry);
}  // namespace visatec
