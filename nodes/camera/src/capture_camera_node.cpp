#include "capture_camera_node.hpp"

#include <algorithm>
#include <cctype>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

namespace visatec {

NodeSpec CaptureCameraNode::spec() {
  return NodeSpec("camera.Capture",
                  "Frames from a camera or a file through OpenCV VideoCapture: `source` is a device index (\"0\"), "
                  "a video file, an image sequence pattern (img_%03d.png) or a stream URL. Ends the run when the "
                  "source has no more frames.")
      .output<cv::Mat>("image", "the frame, 8-bit BGR (or grey)")
      .required_param("source", ParamType::String, "device index, video file, image pattern or URL")
      .param("width", 0, "requested frame width; 0: the device's default").range(0, 20000)
      .param("height", 0, "requested frame height; 0: the device's default").range(0, 20000)
      .param("max_frames", 0, "stop after this many frames; 0: when the source ends").range(0, 1e12)
      .param("grayscale", false, "output a single-channel grey image");
}

void CaptureCameraNode::open(const OpenContext& context) {
  const auto& p = context.params();
  source_ = p.get_string("source");
  const bool device = !source_.empty() && std::all_of(source_.begin(), source_.end(), [](unsigned char c) {
    return std::isdigit(c);
  });
  bool opened = false;
  try {
    if (device) {
      opened = capture_.open(std::stoi(source_));
    } else {
      const bool url = source_.find("://") != std::string::npos;
      const std::string location = url ? source_ : context.resolve_path(source_).string();
      const bool pattern = source_.find('%') != std::string::npos;
      if (!url && !pattern && !std::filesystem::exists(location))
        throw std::runtime_error(context.node_id() + ": cannot open video source '" + source_ + "' (no such file)");
      opened = capture_.open(location);
    }
  } catch (const cv::Exception& e) {  // some backends throw instead of failing
    throw std::runtime_error(context.node_id() + ": cannot open video source '" + source_ + "': " + e.what());
  }
  if (!opened || !capture_.isOpened())
    throw std::runtime_error(context.node_id() + ": cannot open video source '" + source_ + "'" +
                             (device ? " (no such camera device)" : " (no such file, or no backend reads it)"));
  if (p.get_int("width") > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, double(p.get_int("width")));
  if (p.get_int("height") > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, double(p.get_int("height")));
  max_frames_ = p.get_int("max_frames");
  grayscale_ = p.get_bool("grayscale");
}

void CaptureCameraNode::process(ProcessContext& context) {
  cv::Mat frame;
  if ((max_frames_ > 0 && frames_ >= max_frames_) || !capture_.read(frame) || frame.empty()) {
    context.end_of_stream();
    return;
  }
  ++frames_;
  if (grayscale_ && frame.channels() == 3) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
  context.output("image", std::move(frame));
}

void CaptureCameraNode::close() { capture_.release(); }

}  // namespace visatec
