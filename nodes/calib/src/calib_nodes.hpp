#pragma once
// The calibration area's node registrations, one a node type, and what they share.
#include <filesystem>
#include <string>
#include <system_error>

namespace visatec {
class Registry;
void add_camera_node(Registry& registry);
void add_hand_eye_node(Registry& registry);

namespace calib {
// Empty when `file` can take an OpenCV FileStorage file written there, else why not.
inline std::string check_output_file(const std::filesystem::path& file) {
  if (file.empty()) return "";
  std::string why = "'";
  why += file.string();
  const auto extension = file.extension();
  std::error_code error;
  if (extension != ".yaml" && extension != ".yml" && extension != ".xml" && extension != ".json")
    why += "' must end in .yaml, .yml, .xml or .json (the OpenCV FileStorage formats)";
  else if (std::filesystem::is_directory(file, error))
    why += "' is a folder";
  else
    why.clear();
  return why;
}
}  // namespace calib
}  // namespace visatec
