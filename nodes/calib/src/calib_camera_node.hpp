#pragma once
#include <filesystem>
#include <optional>

#include "visatec/calib/camera_calibration.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/node.hpp"

namespace visatec {

class CalibCameraNode : public Node {
 public:
  static NodeSpec spec();
  void open(const OpenContext& context) override;
  void process(ProcessContext& context) override;
  void close() override;
  // The calibration, once done (tests and the node's close read it).
  const std::optional<calib::CameraCalibration>& result() const { return result_; }

 private:
  void calibrate();

  calib::Chessboard board_;
  std::int64_t images_ = 0;
  calib::DistortionModel model_ = calib::DistortionModel::Full;
  std::filesystem::path output_;
  std::string node_id_;
  cv::Size size_;
  std::vector<std::vector<cv::Point2f>> corners_;
  std::optional<calib::CameraCalibration> result_;
};

}  // namespace visatec
