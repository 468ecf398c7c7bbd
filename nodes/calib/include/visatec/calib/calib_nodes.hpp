#pragma once
// Calibration nodes: calib.Camera, calib.HandEye.
namespace visatec {
class Registry;
void register_calib_nodes(Registry& registry);
}  // namespace visatec
