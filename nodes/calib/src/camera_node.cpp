// calib.Camera: collects chessboard views and calibrates the camera.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "calib_nodes.hpp"
#include "visatec/calib/camera_calibration.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

namespace {

struct CalibrateCameraOptions {
  int board_cols = calib::Chessboard{}.cols;
  int board_rows = calib::Chessboard{}.rows;
  double square_size = calib::Chessboard{}.square;
  std::int64_t images = 0;
  calib::DistortionModel distortion = calib::DistortionModel::Full;
  std::filesystem::path path;

  calib::Chessboard board() const { return {board_cols, board_rows, square_size}; }

  template <class Schema>
  static void describe(Schema& s) {
    s.field("board_cols", &CalibrateCameraOptions::board_cols, "inner corners along a board row").range(2, 1000);
    s.field("board_rows", &CalibrateCameraOptions::board_rows, "inner corners along a board column").range(2, 1000);
    s.field("square_size", &CalibrateCameraOptions::square_size, "square side in metres").range(1e-6, 10);
    s.field("images", &CalibrateCameraOptions::images,
            "calibrate after this many images with the board found; 0: at close")
        .range(0, 100000);
    s.field("distortion", &CalibrateCameraOptions::distortion,
            "distortion coefficients estimated: none, radial (k1 k2), full (k1 k2 p1 p2 k3)",
            {{"none", calib::DistortionModel::None},
             {"radial", calib::DistortionModel::Radial},
             {"full", calib::DistortionModel::Full}});
    s.field("path", &CalibrateCameraOptions::path,
            "OpenCV calibration YAML written on calibration (its folder is created); empty: none")
        .output_file({".yaml", ".yml", ".xml", ".json"});
  }
};

class CameraNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "a view of the chessboard"};
  static constexpr Output<CameraModel> kCamera{"camera", "intrinsics and distortion, once calibrated"};
  static constexpr Output<double> kRms{"rms", "RMS reprojection error in pixels, once calibrated"};

  static NodeSpec spec() {
    return NodeSpec("calib.Camera",
                    "Intrinsic calibration from chessboard views (cv::calibrateCamera), one image per tick. "
                    "Calibrates when `images` boards were found (and outputs camera and rms from then on), "
                    "or at close when `images` is 0; writes `path` as OpenCV calibration YAML.")
        .ports(kImage, kCamera, kRms)
        .options<CalibrateCameraOptions>();
  }

  void open(const OpenContext& context) override {
    const auto& o = context.options<CalibrateCameraOptions>();
    board_ = o.board();
    images_ = o.images;
    model_ = o.distortion;
    path_ = o.path;
    node_id_ = context.node_id();
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  }

  void process(ProcessContext& context) override {
    const auto& image = kImage(context);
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
      kCamera.send(context, result_->camera);
      kRms.send(context, result_->rms);
    }
  }

  void close() override {
    if (result_ || corners_.empty()) return;
    // close() also runs after a failed run: report, never throw over the first error.
    try {
      calibrate();
    } catch (const std::exception& e) {
      spdlog::error("{}: calibration at close failed: {}", node_id_, e.what());
    }
  }

 private:
  void calibrate() {
    result_ = calib::calibrate_camera(corners_, size_, board_, model_);
    spdlog::info("{}: calibrated from {} boards, rms {:.4f} px, fx {:.3f} fy {:.3f} cx {:.3f} cy {:.3f}", node_id_,
                 corners_.size(), result_->rms, result_->camera.fx(), result_->camera.fy(), result_->camera.cx(),
                 result_->camera.cy());
    if (!path_.empty()) result_->camera.write(path_);
  }

  calib::Chessboard board_;
  std::int64_t images_ = 0;
  calib::DistortionModel model_ = calib::DistortionModel::Full;
  std::filesystem::path path_;
  std::string node_id_;
  cv::Size size_;
  std::vector<std::vector<cv::Point2f>> corners_;
  std::optional<calib::CameraCalibration> result_;
};

}  // namespace

void add_camera_node(Registry& registry) { registry.add<CameraNode>(); }

}  // namespace visatec
