// calib.HandEye: pairs robot poses with board poses and solves for the camera in the tool.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "calib_nodes.hpp"
#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

namespace {

struct HandEyeOptions {
  int board_cols = calib::Chessboard{}.cols;
  int board_rows = calib::Chessboard{}.rows;
  double square_size = calib::Chessboard{}.square;
  std::filesystem::path camera_file;
  calib::HandEyeMethod method = calib::HandEyeMethod::Park;
  std::int64_t poses = 0;
  std::filesystem::path path;

  calib::Chessboard board() const { return {board_cols, board_rows, square_size}; }

  template <class Schema>
  static void describe(Schema& s) {
    using calib::HandEyeMethod;
    s.field("board_cols", &HandEyeOptions::board_cols, "inner corners along a board row").range(2, 1000);
    s.field("board_rows", &HandEyeOptions::board_rows, "inner corners along a board column").range(2, 1000);
    s.field("square_size", &HandEyeOptions::square_size, "square side in metres").range(1e-6, 10);
    s.field("camera_file", &HandEyeOptions::camera_file,
            "OpenCV calibration YAML for board images; empty: use the camera input");
    s.field("method", &HandEyeOptions::method, "cv::calibrateHandEye method",
            {{"tsai", HandEyeMethod::Tsai},
             {"park", HandEyeMethod::Park},
             {"horaud", HandEyeMethod::Horaud},
             {"andreff", HandEyeMethod::Andreff},
             {"daniilidis", HandEyeMethod::Daniilidis}});
    s.field("poses", &HandEyeOptions::poses, "solve after this many pose pairs; 0: at close").range(0, 100000);
    s.field("path", &HandEyeOptions::path, "YAML file for the hand-eye pose (its folder is created); empty: none")
        .output_file({".yaml", ".yml", ".xml", ".json"});
    s.check([](const HandEyeOptions& o, OptionsCheck& c) {
      if (o.camera_file.empty()) return;
      try {
        (void)CameraModel::read(o.camera_file);
      } catch (const std::exception& e) {
        c.error("camera_file", e.what());
      }
    });
  }
};

class HandEyeNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "the robot state; its wMt is the tool in the world"};
  static constexpr OptionalInput<cv::Mat> kImage{"image", "a view of the chessboard"};
  static constexpr OptionalInput<Pose> kBoardPose{"board_pose", "the board in the camera, cMo (instead of an image)"};
  static constexpr OptionalInput<CameraModel> kCamera{"camera", "intrinsics for the image (instead of camera_file)"};
  static constexpr Output<Pose> kHandEye{"hand_eye", "tMc, the camera in the tool, once solved"};

  static NodeSpec spec() {
    return NodeSpec("calib.HandEye",
                    "Eye-in-hand calibration (cv::calibrateHandEye): per tick the robot state (wMt) and either the "
                    "board pose cMo or an image of the chessboard (its pose by solvePnP with the `camera` input or "
                    "`camera_file`). Solves when `poses` pairs are collected (outputs hand_eye, tMc, from then on) "
                    "or at close when `poses` is 0; writes `path`.")
        .ports(kState, kImage, kBoardPose, kCamera, kHandEye)
        .options<HandEyeOptions>();
  }

  void open(const OpenContext& context) override {
    const auto& o = context.options<HandEyeOptions>();
    board_ = o.board();
    method_ = o.method;
    poses_ = o.poses;
    node_id_ = context.node_id();
    if (!o.camera_file.empty()) camera_file_model_ = CameraModel::read(o.camera_file);
    path_ = o.path;
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  }

  void process(ProcessContext& context) override {
    if (!tMc_) {
      const auto& state = kState(context);
      std::optional<Pose> cMo;
      if (const Pose* board_pose = kBoardPose.get(context)) {
        cMo = *board_pose;
      } else if (const cv::Mat* image = kImage.get(context)) {
        const CameraModel* camera = kCamera.has(context) ? kCamera.get(context)
                                    : camera_file_model_ ? &*camera_file_model_
                                                         : nullptr;
        if (!camera)
          throw calib::CalibrationError(node_id_ +
                                        ": a board image needs intrinsics: connect `camera` or set camera_file");
        cMo = calib::board_pose(*image, *camera, board_);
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
    if (tMc_) kHandEye.send(context, *tMc_);
  }

  void close() override {
    if (tMc_ || wMt_.empty()) return;
    try {
      solve();
    } catch (const std::exception& e) {
      spdlog::error("{}: hand-eye calibration at close failed: {}", node_id_, e.what());
    }
  }

 private:
  void solve() {
    tMc_ = calib::hand_eye(wMt_, cMo_, method_);
    spdlog::info("{}: tMc {} from {} pose pairs ({})", node_id_, tMc_->to_string(), wMt_.size(), to_string(method_));
    if (!path_.empty()) calib::write_hand_eye(path_, *tMc_, method_, wMt_.size());
  }

  calib::Chessboard board_;
  calib::HandEyeMethod method_ = calib::HandEyeMethod::Park;
  std::int64_t poses_ = 0;
  std::optional<CameraModel> camera_file_model_;
  std::filesystem::path path_;
  std::string node_id_;
  std::vector<Pose> wMt_;
  std::vector<Pose> cMo_;
  std::optional<Pose> tMc_;
};

}  // namespace

void add_hand_eye_node(Registry& registry) { registry.add<HandEyeNode>(); }

}  // namespace visatec
