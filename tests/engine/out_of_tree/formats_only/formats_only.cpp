// Composes two poses and projects a point with only visatec_formats linked.
#include <cstdio>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"

int main() {
  using visatec::Pose;
  const Pose wMt = Pose::from_array({0.1, 0.0, 0.5, 0.0, 0.0, 0.0});
  const Pose tMc = Pose::from_array({0.0, 0.2, 0.0, 0.0, 0.0, 0.0});
  const auto camera = visatec::CameraModel::from_fov(640, 480, 1.0);
  const auto pixel = camera.project((wMt * tMc).inverse().transform({0.1, 0.2, 1.5}));
  std::printf("%s %.1f %.1f\n", (wMt * tMc).to_string().c_str(), pixel.x, pixel.y);
  return 0;
}
