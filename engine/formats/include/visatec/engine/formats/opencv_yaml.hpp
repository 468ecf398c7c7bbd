#pragma once
// A file in the YAML dialect of OpenCV's cv::FileStorage (a "%YAML:1.0" first
// line, matrices as maps tagged !!opencv-matrix with rows, cols, dt and data),
// read with yaml-cpp instead of OpenCV: OpenCV 4.6's own parser never returns
// from some malformed files (tools/fuzz/README.md, calibration_yaml). Only the
// top-level entries are looked up, which is what calibration files hold. Every
// error is a std::runtime_error "FILE: not KIND: 'ENTRY' why", KIND the
// reader's description of the file ("an OpenCV calibration file").
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace visatec {

class OpenCvYamlFile {
 public:
  // Throws when the file cannot be read, holds a NUL byte, is not YAML or has
  // no map at its top level.
  static OpenCvYamlFile read(const std::filesystem::path& file, const std::string& kind);

  bool contains(const std::string& key) const;
  int integer(const std::string& key) const;  // a whole number within int
  std::vector<double> numbers(const std::string& key) const;  // a list of numbers
  // A one-channel !!opencv-matrix (dt d, f, i, s, w, u or c) as CV_64F; its
  // data must hold rows x cols numbers, at most max_elements.
  cv::Mat matrix(const std::string& key, int max_elements) const;

  // Throws the file's error for `why` about entry `key` ("" for the file).
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

 private:
  struct Entries;
  std::shared_ptr<const Entries> entries_;
  std::string source_;
  std::string kind_;
};

// Whether `file` is read as OpenCV's YAML: any extension but .xml, .json and
// .gz (compressed), which cv::FileStorage reads.
bool is_opencv_yaml_file(const std::filesystem::path& file);

}  // namespace visatec
