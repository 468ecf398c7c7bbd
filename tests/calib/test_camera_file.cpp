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

std::string matrix(const char* name, long long rows, long long cols, const char* type, const char* data) {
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
        ": not an OpenCV calibration file: 'camera_matrix' has dt '2d': one channel of d, f, i, s, w, u or c is read");
  CHECK(error_reading(matrix("camera_matrix", 2, 3, "d", "1, 2, 3, 4, 5, 6")) ==
        ": not an OpenCV calibration file: 'camera_matrix' must be 3x3");
  CHECK_THAT(error_reading(K + matrix("distortion_coefficients", 1, 2, "\"2d\"", "0.1, 0, 0, 0")),
             Catch::StartsWith(": not an OpenCV calibration file: 'distortion_coefficients' has dt '2d'"));
  CHECK(error_reading(K + matrix("distortion_coefficients", 2, 2, "d", "0.1, 0, 0, 0")) ==
        ": not an OpenCV calibration file: 'distortion_coefficients' must be one row or column of numbers");
  // Found by the calibration_yaml fuzz target: OpenCV allocated 51 GB for
  // "cols: ,"; sizes are checked before it reads a matrix.
  CHECK(error_reading("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: ,\n   dt: d\n   data: [ 1 ]\n") ==
        ": not an OpenCV calibration file: not valid YAML: end of map not found at line 7");
  CHECK(error_reading("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: x\n   dt: d\n   data: [ 1 ]\n") ==
        ": not an OpenCV calibration file: 'camera_matrix.cols' is not a whole number");
  CHECK(error_reading(K + matrix("distortion_coefficients", 100000, 100000, "d", "0")) ==
        ": not an OpenCV calibration file: 'distortion_coefficients' is 100000x100000, more than 14 numbers or "
        "negative");
  CHECK(error_reading(K + matrix("distortion_coefficients", 4294967296, 4294967296, "d", "0")) ==
        ": not an OpenCV calibration file: 'distortion_coefficients' is 4294967296x4294967296, more than 14 numbers "
        "or negative");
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

// Found by the calibration_yaml fuzz target: OpenCV 4.6's cv::FileStorage never
// returns from this 4-line file; YAML calibration files are read with yaml-cpp.
TEST_CASE("a calibration file OpenCV's YAML parser hangs on is one error naming the file") {
  const std::string hang = "%YAML:1.0\n---\n   rows: 2\n  .0e-01\n";
  const auto file = test::scratch_folder("calib/camera_file") / "hang.yaml";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << hang;
  // yaml-cpp reads "2 .0e-01" as the value of rows, so what is missing is named.
  CHECK_THROWS_WITH(CameraModel::read(file),
                    Catch::Equals(file.string() + ": not an OpenCV calibration file: 'image_width' is missing"));
  CHECK_THROWS_WITH(calib::read_hand_eye(file), Catch::Equals(file.string() + ": not a hand-eye file: 'tMc' is missing"));
  const std::string fuzzed = test::read_file(std::filesystem::path(VISATEC_SOURCE_DIR) /
                                             "tests/fuzz/regressions/calibration_yaml/fuzzer_high_bytes_hang_opencv");
  std::ofstream(file, std::ios::binary | std::ios::trunc) << fuzzed.substr(1);
  CHECK_THROWS_WITH(CameraModel::read(file), Catch::Contains(file.string()));
}

TEST_CASE("OpenCV's own calibration YAML, XML and JSON files read the same camera") {
  CameraModel camera = CameraModel::from_fov(320, 240, 0.7);
  camera.distortion = {0.1, -0.02, 0.001, 0.0005, 0.003};
  const auto dir = test::scratch_folder("calib/camera_file_formats");
  for (const char* name : {"camera.yaml", "camera.yml", "camera.xml", "camera.json"}) {
    INFO(name);
    camera.write(dir / name);  // cv::FileStorage's writer, as OpenCV's calibration tools write them
    const CameraModel back = CameraModel::read(dir / name);
    CHECK(back.width == 320);
    CHECK(back.height == 240);
    CHECK(cv::norm(cv::Mat(back.camera_matrix), cv::Mat(camera.camera_matrix)) < 1e-12);
    CHECK(back.distortion == camera.distortion);
  }
}
