#include "visatec/fusion/pose_history.hpp"

#include <cmath>
#include <stdexcept>

#include "visatec/knowledge/view_coordinates.hpp"

namespace visatec::fusion {

Pose transfer_to_camera(const Pose& c1Mo, const Pose& wMc1, const Pose& wMc2) { return wMc2.inverse() * wMc1 * c1Mo; }

ObjectHypotheses transfer_to_camera(const ObjectHypotheses& hypotheses, const Pose& wMc1, const CameraModel& camera2) {
  if (!camera2.wMc) throw std::invalid_argument("pose history: the camera has no pose wMc");
  ObjectHypotheses moved = hypotheses;
  for (ObjectHypothesis& h : moved.ranked) {
    h.cMo = transfer_to_camera(h.cMo, wMc1, *camera2.wMc);
    if (!(h.cMo.translation.z() > 0.0)) {
      h.confidence = 0.0;  // behind the camera now: no cue
      continue;
    }
    knowledge::set_view_labels(h, camera2);
  }
  return moved;
}

std::string check_pose_history_options(const PoseHistoryOptions& o, std::string* which) {
  if (!(o.forget_factor > 0.0 && o.forget_factor <= 1.0)) {
    if (which) *which = "forget_factor";
    return "must be within (0, 1]";
  }
  if (o.views < 1 || o.views > 1000) {
    if (which) *which = "views";
    return "must be within 1..1000";
  }
  return "";
}

PoseHistory::PoseHistory(PoseHistoryOptions options) : options_(options) {
  if (std::string which, why = check_pose_history_options(options_, &which); !why.empty())
    throw std::invalid_argument("pose history: " + which + " " + why);
}

void PoseHistory::add(std::int64_t step, const CameraModel& camera, std::vector<ObjectHypotheses> estimates) {
  if (!camera.wMc) throw std::invalid_argument("pose history: the camera of step " + std::to_string(step) + " has no pose wMc");
  if (!views_.empty() && step <= views_.back().step)
    throw std::invalid_argument("pose history: step " + std::to_string(step) + " is not after step " +
                                std::to_string(views_.back().step));
  views_.push_back({step, *camera.wMc, std::move(estimates)});
  current_ = camera;
  while (views_.size() > options_.views) views_.pop_front();
}

double PoseHistory::weight(std::int64_t age) const { return std::pow(options_.forget_factor, double(age)); }

double PoseHistory::current_weight() const { return views_.empty() ? 0.0 : double(views_.back().estimates.size()); }

std::vector<Cue> PoseHistory::cues() const {
  std::vector<Cue> out;
  if (views_.empty()) return out;
  const std::int64_t now = views_.back().step;
  for (const View& view : views_) {
    const double w = weight(now - view.step);
    for (const ObjectHypotheses& estimate : view.estimates)
      out.push_back({view.step == now ? estimate : transfer_to_camera(estimate, view.wMc, current_), w});
  }
  return out;
}

}  // namespace visatec::fusion
