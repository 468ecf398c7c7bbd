// calib.Camera: collects chessboard views and calibrates the camera.
#include "calib_camera_node.hpp"

#include <spdlog/spdlog.h>

namespace visatec {

NodeSpec CalibCameraNode::spec() {
  return NodeSpec("calib.Camera",
                  "Intrinsic calibration from chessboard views (cv::calibrateCamera), one image per tick. "
                  "Calibrates when `images` boards were found (and outputs camera and rms from then on), "
                  "or at close when `images` is 0; writes `output` as OpenCV calibration YAML.")
      .input<cv::Mat>("image", "a view of the chessboard")
      .output<CameraModel>("camera", "intrinsics and distortion, once calibrated")
      .output<double>("rms", "RMS reprojection error in pixels, once calibrated")
      .param("board_cols", 9, "inner corners along a board row").range(2, 1000)
      .param("board_rows", 6, "inner corners along a board column").range(2, 1000)
      .param("square_size", 0.025, "square side in metres").range(1e-6, 10)
      .param("images", 0, "calibrate after this many images with the board found; 0: at close").range(0, 100000)
      .param("distortion", "full", "distortion coefficients estimated: none, radial (k1 k2), full (k1 k2 p1 p2 k3)")
      .choices({"none", "radial", "full"})
      .param("output", "", "OpenCV calibration YAML written on calibration; empty: none");
}

void CalibCameraNode::open(const OpenContext& context) {
  const auto& p = context.params();
  board_ = {int(p.get_int("board_cols")), int(p.get_int("board_rows")), p.get_float("square_size")};
  images_ = p.get_int("images");
  model_ = calib::distortion_model(p.get_string("distortion"));
  const auto& output = p.get_string("output");
  output_ = output.empty() ? std::filesystem::path() : context.resolve_path(output);
  node_id_ = context.node_id();
}

void CalibCameraNode::calibrate() {
  result_ = calib::calibrate_camera(corners_, size_, board_, model_);
  spdlog::info("{}: calibrated from {} boards, rms {:.4f} px, fx {:.3f} fy {:.3f} cx {:.3f} cy {:.3f}", node_id_,
               corners_.size(), result_->rms, result_->camera.fx(), result_->camera.fy(), result_->camera.cx(),
               result_->camera.cy());
  if (!output_.empty()) result_->camera.write(output_);
}

void CalibCameraNode::process(ProcessContext& context) {
  const auto& image = context.input<cv::Mat>("image");
  if (!result_) {
    if (size_.area() == 0) size_ = image.size();
    if (image.size() != size_)
      throw calib::CalibrationError(node_id_ + ": image " + std::to_string(image.cols) + "x" +
                                    std::to_string(image.rows) + " differs from the first (" +
                                    std::to_string(size_.width) + "x" + std::to_string(size_.height) + ")");
    if (auto corners = calib::find_chessboard(image, board_))
      corners_.push_back(std::move(*corners));
    else
      spdlog::warn("{}: no {}x{} chessboard at tick {}", node_id_, board_.cols, board_.rows, context.tick());
    if (images_ > 0 && std::int64_t(corners_.size()) >= images_) calibrate();
  }
  if (result_) {
    context.output("camera", result_->camera);
    context.output("rms", result_->rms);
  }
}

void CalibCameraNode::close() {
  if (result_ || corners_.empty()) return;
  // close() also runs after a failed run: report, never throw over the first error.
  try {
    calibrate();
  } catch (const std::exception& e) {
    spdlog::error("{}: calibration at close failed: {}", node_id_, e.what());
  }
}

}  // namespace visatec
