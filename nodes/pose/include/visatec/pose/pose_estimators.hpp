#pragma once
// Every trainable pose estimator, by name: the knowledge library's reference
// (ncc_nearest_view) and the pose area's estimators. knowledge.Train and
// knowledge.Estimate make their estimators from this catalog.
#include "visatec/knowledge/estimator_catalog.hpp"

namespace visatec::pose {

knowledge::EstimatorCatalog pose_estimators();

}  // namespace visatec::pose
