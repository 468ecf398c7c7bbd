#pragma once
// The interface every trainable pose estimator implements (seed 6.1.2: the
// training views "are sent to different algorithms ... [which] build up their
// neural network or database of features"): train on labelled views, save and
// load its database (one versioned file in the knowledge base), estimate on an
// image with its camera. Training adds views to what the estimator holds, so a
// later training run extends the database without redoing the old views
// (seed 4.3.1).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::knowledge {

// One training view with its ground truth.
struct LabelledView {
  std::size_t id = 0;   // the view's number in the knowledge base (rgb/NNNNNN.png)
  cv::Mat image;        // 8-bit BGR or grey
  CameraModel camera;   // intrinsics and wMc
  Pose cMo;             // the object in the camera
  ViewLabel label;      // theta, phi, roll, distance
  bool optimal = false; // the render at the knowledge base's optimal view (seed 6.1.2; between the
                        // training views, id = their count), given to in-plane estimators only
};

class TrainableEstimator {
 public:
  virtual ~TrainableEstimator() = default;
  // The name in knowledge.yaml and in hypotheses ("ncc_nearest_view").
  virtual std::string name() const = 0;
  // The version of its database file; a file of another version is refused.
  virtual std::uint32_t database_version() const = 0;
  // An algorithm that measures only the rotation in the image plane and the
  // position (seed 6.2's 2D algorithm): trained on the optimal view, not a
  // candidate for choosing it.
  virtual bool in_plane_only() const { return false; }
  // The database's file name inside the knowledge base's folder.
  std::string database_file() const { return name() + ".db"; }

  // Adds `views` to the database.
  virtual void train(const std::vector<LabelledView>& views) = 0;
  virtual std::size_t trained_views() const = 0;
  // Throws KnowledgeError naming the file.
  virtual void save(const std::filesystem::path& file) const = 0;
  virtual void load(const std::filesystem::path& file) = 0;
  // Up to `count` hypotheses, best first (seed 4.5.1: five guesses).
  virtual ObjectHypotheses estimate(const cv::Mat& image, const CameraModel& camera, std::size_t count = 5) const = 0;
};

}  // namespace visatec::knowledge
