#pragma once
// Multi-cue integration over views (seed 4.5.3). Each view's estimates are
// kept with the camera pose at which they were made; at a later view they are
// moved to the current camera by eq. 4.15,
//
//   c2Mo = inverse(wMc2) * wMc1 * c1Mo,
//
// and join the current estimates as cues whose confidences are weighted by a
// forget factor f that falls with their age. The seed's eq. 4.16 is garbled in
// its text ("w_i = (n - i)f", which would grow with age); it is read here as
// the forget factor to the power of the age: w_i = f^(n - i) for the estimate
// of step i at step n, so the current view weighs 1 and, with the seed's
// f = 0.7, the one before 0.7, then 0.49, ...
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/fusion/multi_cue.hpp"

namespace visatec::fusion {

// Eq. 4.15: an estimate made at camera pose wMc1, seen from wMc2.
Pose transfer_to_camera(const Pose& c1Mo, const Pose& wMc1, const Pose& wMc2);
// Every hypothesis moved by eq. 4.15; the view labels (theta, phi, alpha, u, v)
// are recomputed for `camera2` (its intrinsics; its wMc is wMc2).
ObjectHypotheses transfer_to_camera(const ObjectHypotheses& hypotheses, const Pose& wMc1,
                                    const CameraModel& camera2);

struct PoseHistoryOptions {
  double forget_factor = 0.7;  // seed 4.5.3
  std::size_t views = 5;       // the views kept, the current one included; 1: no history
};

std::string check_pose_history_options(const PoseHistoryOptions& options, std::string* which = nullptr);

class PoseHistory {
 public:
  explicit PoseHistory(PoseHistoryOptions options = {});

  // The estimates of every estimator on the view of `step` (steps rise), taken
  // with `camera` (camera.wMc is required). Views older than `views` are dropped.
  void add(std::int64_t step, const CameraModel& camera, std::vector<ObjectHypotheses> estimates);
  // The cues of the kept views, moved to the camera of the newest view and
  // weighted by f^(age in steps): the newest view's weigh 1.
  std::vector<Cue> cues() const;
  // The summed weight of the newest view's cues (its estimate count): the
  // reference weight of integrate_cues over these cues.
  double current_weight() const;
  // The weight of an estimate `age` steps old: forget_factor^age.
  double weight(std::int64_t age) const;
  std::size_t size() const { return views_.size(); }
  void clear() { views_.clear(); }

 private:
  struct View {
    std::int64_t step = 0;
    Pose wMc;
    std::vector<ObjectHypotheses> estimates;
  };
  PoseHistoryOptions options_;
  std::deque<View> views_;
  CameraModel current_;  // the newest view's camera
};

}  // namespace visatec::fusion
