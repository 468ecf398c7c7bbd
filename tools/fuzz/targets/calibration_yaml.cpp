// Fuzz target: the calibration files read through OpenCV's FileStorage. The
// first byte picks the reader: even, the camera calibration YAML
// (CameraModel::read: image_width, image_height, camera_matrix,
// distortion_coefficients); odd, the hand-eye YAML (calib::read_hand_eye).
// Every failure must be an error naming the file, and a camera read must be
// one that makes sense (positive size, 3x3 matrix).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/formats/camera_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace visatec;
  if (size == 0) return 0;
  const std::string input(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto file = fuzz::scratch_folder() / "calibration.yaml";
  fuzz::write_file(file, input);
  try {
    if (data[0] % 2 == 0) {
      const CameraModel camera = CameraModel::read(file);
      if (camera.width <= 0 || camera.height <= 0) {
        std::fprintf(stderr, "fuzz: a camera of %dx%d pixels was read\n", camera.width, camera.height);
        std::abort();
      }
    } else {
      calib::read_hand_eye(file);
    }
  } catch (const std::exception& e) {
    fuzz::require_names(e, file.string());
  }
  return 0;
}
