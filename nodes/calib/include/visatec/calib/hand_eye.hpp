#pragma once
// Hand-eye calibration (eye in hand): the camera in the tool, tMc, from robot
// poses wMt and board poses cMo taken together (cv::calibrateHandEye, with
// gripper = tool, base = world, target = board).
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/calib/chessboard.hpp"

namespace visatec::calib {

enum class HandEyeMethod { Tsai, Park, Horaud, Andreff, Daniilidis };
HandEyeMethod hand_eye_method(const std::string& name);  // tsai | park | horaud | andreff | daniilidis
const char* to_string(HandEyeMethod method);

// Throws CalibrationError for mismatched lists or fewer than 3 pose pairs.
Pose hand_eye(const std::vector<Pose>& wMt, const std::vector<Pose>& cMo, HandEyeMethod method = HandEyeMethod::Park);

// Writes tMc as OpenCV YAML: `tMc` [x, y, z, rx, ry, rz], `method`, `pose_pairs`.
void write_hand_eye(const std::filesystem::path& file, const Pose& tMc, HandEyeMethod method, std::size_t pose_pairs);
// Reads a file written by write_hand_eye. Throws CalibrationError naming the file.
Pose read_hand_eye(const std::filesystem::path& file);

}  // namespace visatec::calib
