// CameraModel::read and calib::read_hand_eye on files of the wrong shape, found
// by the calibration_yaml fuzz target and its seeds: each is one error naming
// the file, never an OpenCV assertion or numbers read from the wrong place.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "support/scratch_files.hpp"
#include "visatec/calib/chessboard.hpp"
#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/formats/camera_model.hpp"

using namespace visatec;

namespace {

std::string error_reading(const std::string& text, bool hand_eye = false) {
  const auto file = test::scratch_folder("calib/camera_file") / "camera.yaml";
  const std::string head = hand_eye ? "%YAML:1.0\n---\n" : "%YAML:1.0\n---\nimage_width: 80\nimage_height: 60\n";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << head << text;
  try {
    if (hand_eye)
      calib::read_hand_eye(file);
    else
      CameraModel::read(file);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    return what.find(file.string()) == 0 ? what.substr(file.string().size()) : "not naming the file: " + what;
  } catch (const std::exception& e) {
    return std::string("not a runtime_error: ") + e.what();
  }
  return "";
}

std::string matrix(const char* name, int rows, int cols, const char* type, const char* data) {
  return std::string(name) + ": !!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " +
         std::to_string(cols) + "\n   dt: " + type + "\n   data: [ " + data + " ]\n";
}

}  // namespace

TEST_CASE("a camera file of the wrong shape is one error naming the file") {
  const std::string K = matrix("camera_matrix", 3, 3, "d", "60, 0, 39.5, 0, 60, 29.5, 0, 0, 1");
  CHECK(error_reading(K).empty());
  CHECK(error_reading(K + matrix("distortion_coefficients", 1, 5, "d", "0.1, 0, 0, 0, 0")).empty());
  CHECK_THAT(error_reading("camera_matrix: [1, 2, 3]\n"), Catch::StartsWith(": not an OpenCV calibration file"));
  CHECK_THAT(error_reading(matrix("camera_matrix", 3, 3, "d", "1, 2, 3")),
             Catch::StartsWith(": not an OpenCV calibration file"));
  CHECK(error_reading(matrix("camera_matrix", 3, 3, "\"2d\"", "1, 2, 3, 4, 5, 6, 7, 8, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9")) ==
        ": camera_matrix must be 3x3");
  CHECK(error_reading(K + matrix("distortion_coefficients", 1, 2, "\"2d\"", "0.1, 0, 0, 0")) ==
        ": distortion_coefficients must be one row or column of numbers");
  CHECK(error_reading(K + matrix("distortion_coefficients", 2, 2, "d", "0.1, 0, 0, 0")) ==
        ": distortion_coefficients must be one row or column of numbers");
  // Found by the calibration_yaml fuzz target: OpenCV allocated 51 GB for
  // "cols: ,"; sizes are checked before it reads a matrix.
  CHECK(error_reading("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: ,\n   dt: d\n   data: [ 1 ]\n") ==
        ": camera_matrix must be 3x3");
  CHECK(error_reading(K + matrix("distortion_coefficients", 100000, 100000, "d", "0")) ==
        ": distortion_coefficients must be at most 14 numbers");
}

// Found by the calibration_yaml fuzz target: for a key that starts with ':'
// in a nested map OpenCV's parser throws a std::length_error, not a cv::Exception.
TEST_CASE("a calibration file that OpenCV's parser throws a std::length_error for is one error naming the file") {
  const std::string bad_key = "a:\n   b: 3\n   :t: d\n";
  CHECK_THAT(error_reading(bad_key), Catch::StartsWith(": not an OpenCV calibration file"));
  CHECK_THAT(error_reading(bad_key, true), Catch::StartsWith(": not a hand-eye file"));
  CHECK(error_reading("tMc: [ 0, 0, 0.1, 0, 0, 0 ]\nmethod: tsai\npose_pairs: 3\n", true).empty());
}

// Found by the calibration_yaml fuzz target: OpenCV 4.6's YAML parser never
// returns from this 92-byte file with NUL bytes in it.
TEST_CASE("a calibration file holding a NUL byte is refused before OpenCV parses it") {
  const std::string fuzzed =
      test::read_file(std::filesystem::path(VISATEC_SOURCE_DIR) / "tests/fuzz/regressions/calibration_yaml/fuzzer_nul_bytes_hang_opencv");
  const auto file = test::scratch_folder("calib/camera_file") / "nul.yaml";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << fuzzed.substr(1);
  CHECK_THROWS_WITH(CameraModel::read(file), Catch::Contains(file.string()) && Catch::Contains("NUL byte"));
  CHECK_THROWS_WITH(calib::read_hand_eye(file), Catch::Contains(file.string()) && Catch::Contains("NUL byte"));
}
