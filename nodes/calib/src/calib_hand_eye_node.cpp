// calib.HandEye: pairs robot poses with board poses and solves for tMc.
#include "calib_hand_eye_node.hpp"

#include <spdlog/spdlog.h>

namespace visatec {

NodeSpec CalibHandEyeNode::spec() {
  return NodeSpec("calib.HandEye",
                  "Eye-in-hand calibration (cv::calibrateHandEye): per tick the robot state (wMt) and either the "
                  "board pose cMo or an image of the chessboard (its pose by solvePnP with the `camera` input or "
                  "`camera_file`). Solves when `poses` pairs are collected (outputs tMc from then on) or at close "
                  "when `poses` is 0; writes `output`.")
      .input<RobotState>("state", "the robot state; its wMt is the tool in the world")
      .optional_input<cv::Mat>("image", "a view of the chessboard")
      .optional_input<Pose>("board_pose", "the board in the camera, cMo (instead of an image)")
      .optional_input<CameraModel>("camera", "intrinsics for the image (instead of camera_file)")
      .output<Pose>("tMc", "the camera in the tool, once solved")
      .param("board_cols", 9, "inner corners along a board row").range(2, 1000)
      .param("board_rows", 6, "inner corners along a board column").range(2, 1000)
      .param("square_size", 0.025, "square side in metres").range(1e-6, 10)
      .param("camera_file", "", "OpenCV calibration YAML for board images; empty: use the camera input")
      .param("method", "park", "cv::calibrateHandEye method")
      .choices({"tsai", "park", "horaud", "andreff", "daniilidis"})
      .param("poses", 0, "solve after this many pose pairs; 0: at close").range(0, 100000)
      .param("output", "", "YAML file for tMc; empty: none");
}

void CalibHandEyeNode::open(const OpenContext& context) {
  const auto& p = context.params();
  board_ = {int(p.get_int("board_cols")), int(p.get_int("board_rows")), p.get_float("square_size")};
  method_ = calib::hand_eye_method(p.get_string("method"));
  poses_ = p.get_int("poses");
  node_id_ = context.node_id();
  if (!p.get_string("camera_file").empty())
    camera_file_model_ = CameraModel::read(context.resolve_path(p.get_string("camera_file")));
  const auto& output = p.get_string("output");
  output_ = output.empty() ? std::filesystem::path() : context.resolve_path(output);
}

void CalibHandEyeNode::solve() {
  tMc_ = calib::hand_eye(wMt_, cMo_, method_);
  spdlog::info("{}: tMc {} from {} pose pairs ({})", node_id_, tMc_->to_string(), wMt_.size(), to_string(method_));
  if (!output_.empty()) calib::write_hand_eye(output_, *tMc_, method_, wMt_.size());
}

void CalibHandEyeNode::process(ProcessContext& context) {
  if (!tMc_) {
    const auto& state = context.input<RobotState>("state");
    std::optional<Pose> cMo;
    if (context.has("board_pose")) {
      cMo = context.input<Pose>("board_pose");
    } else if (context.has("image")) {
      const CameraModel* camera = context.has("camera") ? &context.input<CameraModel>("camera")
                                  : camera_file_model_ ? &*camera_file_model_
                                                       : nullptr;
      if (!camera)
        throw calib::CalibrationError(node_id_ + ": a board image needs intrinsics: connect `camera` or set camera_file");
      cMo = calib::board_pose(context.input<cv::Mat>("image"), *camera, board_);
      if (!cMo) spdlog::warn("{}: no {}x{} chessboard at tick {}", node_id_, board_.cols, board_.rows, context.tick());
    } else {
      throw calib::CalibrationError(node_id_ + ": neither board_pose nor image at tick " +
                                    std::to_string(context.tick()));
    }
    if (cMo) {
      wMt_.push_back(state.wMt);
      cMo_.push_back(*cMo);
    }
    if (poses_ > 0 && std::int64_t(wMt_.size()) >= poses_) solve();
  }
  if (tMc_) context.output("tMc", *tMc_);
}

void CalibHandEyeNode::close() {
  if (tMc_ || wMt_.empty()) return;
  try {
    solve();
  } catch (const std::exception& e) {
    spdlog::error("{}: hand-eye calibration at close failed: {}", node_id_, e.what());
  }
}

}  // namespace visatec
