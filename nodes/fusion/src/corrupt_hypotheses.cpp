#include "visatec/fusion/corrupt_hypotheses.hpp"

#include <Eigen/Geometry>

#include "visatec/knowledge/view_coordinates.hpp"

namespace visatec::fusion {

ObjectHypotheses corrupt_hypotheses(const ObjectHypotheses& hypotheses, double angle, const CameraModel& camera) {
  ObjectHypotheses out = hypotheses;
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
  for (ObjectHypothesis& h : out.ranked) {
    h.cMo = Pose::from_isometry(h.cMo.to_isometry() * turn);
    const knowledge::ViewCoordinates view = knowledge::view_from_cMo(h.cMo, camera);
    h.theta = view.theta;
    h.phi = view.phi;
    h.alpha = view.alpha;
    h.u = view.u;
    h.v = view.v;
  }
  return out;
}

}  // namespace visatec::fusion
