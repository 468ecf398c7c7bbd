#include "visatec/pose/pose_estimators.hpp"

#include "visatec/pose/log_polar_estimator.hpp"
#include "visatec/pose/tensor_estimator.hpp"
#include "visatec/pose/two_d_estimator.hpp"

namespace visatec::pose {

knowledge::EstimatorCatalog pose_estimators() {
  knowledge::EstimatorCatalog catalog = knowledge::reference_estimators();
  catalog.add(TensorEstimator::kName, [](const std::string& o) { return std::make_unique<TensorEstimator>(o); });
  catalog.add(LogPolarEstimator::kName, [](const std::string& o) { return std::make_unique<LogPolarEstimator>(o); });
  catalog.add(TwoDEstimator::kName, [](const std::string& o) { return std::make_unique<TwoDEstimator>(o); });
  return catalog;
}

}  // namespace visatec::pose
