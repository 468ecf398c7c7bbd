#pragma once
#include <filesystem>
#include <optional>

#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/node.hpp"

namespace visatec {

class CalibHandEyeNode : public Node {
 public:
  static NodeSpec spec();
  void open(const OpenContext& context) override;
  void process(ProcessContext& context) override;
  void close() override;
  const std::optional<Pose>& result() const { return tMc_; }

 private:
  void solve();

  calib::Chessboard board_;
  calib::HandEyeMethod method_ = calib::HandEyeMethod::Park;
  std::int64_t poses_ = 0;
  std::optional<CameraModel> camera_file_model_;
  std::filesystem::path output_;
  std::string node_id_;
  std::vector<Pose> wMt_;
  std::vector<Pose> cMo_;
  std::optional<Pose> tMc_;
};

}  // namespace visatec
