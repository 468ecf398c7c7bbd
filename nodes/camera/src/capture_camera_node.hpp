#pragma once
#include <opencv2/videoio.hpp>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec {

// camera.Capture: frames from a real camera (OpenCV VideoCapture) or a file.
class CaptureCameraNode : public Node {
 public:
  static NodeSpec spec();
  void open(const OpenContext& context) override;
  void process(ProcessContext& context) override;
  void close() override;

 private:
  cv::VideoCapture capture_;
  std::string source_;
  std::int64_t max_frames_ = 0;
  std::int64_t frames_ = 0;
  bool grayscale_ = false;
};

}  // namespace visatec
