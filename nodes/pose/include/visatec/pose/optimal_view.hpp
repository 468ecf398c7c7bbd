#pragma once
// The optimal view of seed 6.1.2: after training, each estimator is applied to
// test images from views around the half-sphere; the optimal view is the one
// whose test image gets the best estimate - the lowest error where the ground
// truth is known, else the highest confidence - per estimator, and overall
// the optimal view of the best estimator (the one with the smallest error, or
// the highest confidence, in its own optimal view). Recorded in the knowledge
// base (KnowledgeBase::optimal_view).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/knowledge/estimator_catalog.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"

namespace visatec::pose {

enum class OptimalViewCriterion {
  error,       // lowest angular error of cMo (seed 6.4), ties by the higher confidence
  confidence,  // highest confidence, ties by the lower error
};

// A test image of a view near training view `view` (index in the knowledge
// base's views), with the object's true pose.
struct TestView {
  std::size_t view = 0;
  cv::Mat image;
  Pose cMo;
};

// One estimator on one test image: its best hypothesis' confidence and the
// angular error of its cMo (radians; pi when there was no hypothesis).
struct ViewTrial {
  std::string estimator;
  std::size_t view = 0;
  double confidence = 0.0;
  double error = 0.0;
};

struct OptimalViewChoice {
  std::size_t view = 0;
  std::string estimator;
  double confidence = 0.0;  // means over the view's test images
  double error = 0.0;
};

struct OptimalViews {
  std::map<std::string, OptimalViewChoice> per_estimator;
  OptimalViewChoice overall;
};

std::vector<ViewTrial> run_view_trials(const std::vector<const knowledge::TrainableEstimator*>& estimators,
                                       const std::vector<TestView>& tests, const CameraModel& camera);

// The trials of a view are averaged first (several test images per view).
// Throws std::invalid_argument when there are no trials.
OptimalViews choose_optimal_views(const std::vector<ViewTrial>& trials,
                                  OptimalViewCriterion criterion = OptimalViewCriterion::error);

struct OptimalViewSearch {
  // Each test view lies this far beside its training view in theta and in phi
  // (the training view's own image would be a trivial best).
  double offset = 3.0 * 3.14159265358979323846 / 180.0;
  OptimalViewCriterion criterion = OptimalViewCriterion::error;
  std::filesystem::path povray = "povray";
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// The whole of 6.1.2 on a trained knowledge base: renders a test view beside
// every training view as the base's views were rendered, runs every trained
// estimator that is not in-plane only (made by `catalog`) on them, chooses the
// optimal view and records it. Throws KnowledgeError (the base) or
// sim::SimError (rendering).
OptimalViews find_optimal_view(const std::filesystem::path& knowledge, const knowledge::EstimatorCatalog& catalog,
                               const OptimalViewSearch& search = {});

// Sets optimal_view in the knowledge base's knowledge.yaml. Throws
// KnowledgeError for a base that cannot be read or a view it does not hold.
void record_optimal_view(const std::filesystem::path& knowledge, std::size_t view);

}  // namespace visatec::pose
