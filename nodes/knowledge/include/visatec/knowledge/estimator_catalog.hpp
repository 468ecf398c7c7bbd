#pragma once
// The trainable estimators a training run or an estimate node can make, by
// name. A catalog is a plain value handed to training and loading, so that an
// area built above the knowledge base (the pose estimators) adds its
// estimators without the knowledge library knowing them and without global
// state: pose::pose_estimators() is the full catalog.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "visatec/knowledge/trainable_estimator.hpp"

namespace visatec::knowledge {

class EstimatorCatalog {
 public:
  // Makes an untrained estimator for `object`.
  using Factory = std::function<std::unique_ptr<TrainableEstimator>(const std::string& object)>;

  // Throws KnowledgeError when `name` is taken already.
  EstimatorCatalog& add(std::string name, Factory factory);
  bool contains(const std::string& name) const;
  // In the order they were added.
  std::vector<std::string> names() const;
  // Throws KnowledgeError for an unknown name, listing the known ones.
  std::unique_ptr<TrainableEstimator> make(const std::string& name, const std::string& object) const;

 private:
  std::vector<std::pair<std::string, Factory>> entries_;
};

// The estimators of the knowledge library itself: ncc_nearest_view.
EstimatorCatalog reference_estimators();

}  // namespace visatec::knowledge
