#include "visatec/pose/pose_estimators.hpp"

namespace visatec::pose {

knowledge::EstimatorCatalog pose_estimators() {
  knowledge::EstimatorCatalog catalog = knowledge::reference_estimators();
  return catalog;
}

}  // namespace visatec::pose
