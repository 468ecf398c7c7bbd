#pragma once
// The optimal view of seed 6.1.2: after training, each estimator is applied to
// test images from views around the half-sphere; the optimal view is the one
// whose test image gets the best estimate - the lowest error where the ground
// truth is known, else the highest confidence - per estimator, and overall
// the optimal view of the best estimator (the one with the smallest error, or
// the highest confidence, in its own optimal view). Recorded in the knowledge
// base (KnowledgeBase::optimal_view) with its render.
//
// The candidates lie between the training views, as in the seed (6.4.4: "the
// optimal view lies away from the training views"): the middle of every cell
// of each training grid, half a step from its rows in theta and its columns in
// phi (views_between_training_views), so that none is a training view and the
// estimators are judged where they must interpolate.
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
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::pose {

enum class OptimalViewCriterion {
  error,       // lowest angular error of cMo (seed 6.4), ties by the higher confidence
  confidence,  // highest confidence, ties by the lower error
};

// A test image of candidate view `view` (its index among the candidates), with
// the object's true pose.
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
  std::size_t view = 0;  // the candidate's index
  std::string estimator;
  double confidence = 0.0;  // means over the view's test images
  double error = 0.0;
  knowledge::ViewLabel label;  // the candidate (set by find_optimal_view)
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

// The candidates of a knowledge base: the middle of every cell of each of its
// grids (theta and phi half a step beyond a training row and column, when the
// next row and column are in the grid; a grid round the whole circle in phi
// also has the cells between its last and first column), at the grid's
// distance and roll, in grid order, leaving out any that is a training view
// (grids that overlap). Empty when no grid has two rows and two columns.
std::vector<knowledge::ViewLabel> views_between_training_views(const knowledge::KnowledgeBase& base);

// The angle between the viewing directions of two views (radians).
double view_direction_angle(const knowledge::ViewLabel& a, const knowledge::ViewLabel& b);

struct OptimalViewSearch {
  OptimalViewCriterion criterion = OptimalViewCriterion::error;
  // Each candidate is scored over five test images, the mean of its trials:
  // the candidate itself and the views half its distance to the nearest
  // training view off in theta and in phi (each way; still no training view).
  // One image per candidate makes the choice a lottery among a grid's worth of
  // candidates, won by an error far below the estimator's usual one. false:
  // the candidate's own image only.
  bool neighbourhood = true;
  std::filesystem::path povray = "povray";
  std::function<void(std::size_t done, std::size_t total)> progress;
  // Renders the candidates' camera poses wMc; empty: POV-Ray, as the base's
  // views were rendered (tests script it).
  std::function<std::vector<cv::Mat>(const std::vector<Pose>& wMc)> render;
};

// The whole of 6.1.2 on a trained knowledge base: renders every candidate
// (views_between_training_views; with its neighbourhood, see
// OptimalViewSearch) as the base's views were rendered, runs every
// trained estimator that is not in-plane only (made by `catalog`) on them,
// chooses the optimal view, records it with its render and trains the
// in-plane estimators on that render. Throws KnowledgeError (the base, or one
// without 3D estimators or candidates) or sim::SimError (rendering).
OptimalViews find_optimal_view(const std::filesystem::path& knowledge, const knowledge::EstimatorCatalog& catalog,
                               const OptimalViewSearch& search = {});

}  // namespace visatec::pose
