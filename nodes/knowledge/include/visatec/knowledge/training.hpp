#pragma once
// Training an object (seed 6.1.2): the camera moves on the half-sphere around
// the object's reference point, each view is rendered by the simulator with its
// exact pose, and every trainable estimator builds its database from the views.
// A second run into the same knowledge base renders and trains only the views
// it does not hold yet (seed 4.3.1); the update is atomic: everything is
// written to a temporary folder beside the base, which then replaces it, so a
// run that fails half-way leaves the previous base as it was.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/knowledge/estimator_catalog.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/render_views.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"
#include "visatec/knowledge/view_grid.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::knowledge {

struct TrainingSettings {
  std::filesystem::path knowledge;     // the knowledge base's folder
  std::string object = "power_socket";  // sim_objects()
  std::filesystem::path scene;          // sim/scenes/workplace.pov
  std::string background = "black_velvet";  // sim_backgrounds(); seed 4.2.3
  Pose wMo;                             // where the object stands: ObjectX, ObjectY, ObjectYaw
  ViewGrid grid;
  CameraModel camera = CameraModel::from_fov(320, 240, 40.0 * 3.14159265358979323846 / 180.0);
  sim::RenderOptions render = [] {
    sim::RenderOptions r;
    r.antialias_depth = 0;
    return r;
  }();
  EstimatorCatalog catalog = reference_estimators();  // the estimators it can train
  std::vector<std::string> estimators;  // empty: every estimator of the catalog
  bool contact_sheet = true;            // contact_sheet.png in the base
  RenderProgress progress;              // rendering progress
};

struct TrainingReport {
  std::size_t views = 0;     // in the knowledge base now
  std::size_t rendered = 0;  // new in this run
  std::vector<std::string> estimators;
};

// Why the settings cannot train ("" when they can); `which` receives the
// setting at fault ("object", "scene", "theta_step", ...).
std::string check_training_settings(const TrainingSettings& settings, std::string* which = nullptr);

// Throws KnowledgeError (settings, an incompatible existing base, files) or
// sim::SimError (rendering); the existing base is then unchanged.
TrainingReport train_object(const TrainingSettings& settings);

// Trains the estimators `names` of the base in `folder` again, from all its
// views, and an in-plane estimator then from the render at the optimal view
// (LabelledView::optimal; each database is replaced atomically, the manifest
// updated): after the optimal view was chosen, the in-plane estimators learn
// it. Throws
// KnowledgeError for a base, view image or name it cannot use.
void retrain_estimators(const std::filesystem::path& folder, const std::vector<std::string>& names,
                        const EstimatorCatalog& catalog);

// Sets optimal_view in the knowledge base's knowledge.yaml and writes its
// render (optimal_view.png). Throws KnowledgeError for a base that cannot be
// read or written, a view off the upper half-sphere or an empty image.
void record_optimal_view(const std::filesystem::path& folder, const ViewLabel& view, const cv::Mat& image);

// The estimator of `name`, made by `catalog` and loaded from the knowledge
// base in `folder`.
std::unique_ptr<TrainableEstimator> load_estimator(const std::filesystem::path& folder, const std::string& name,
                                                   const EstimatorCatalog& catalog = reference_estimators());

}  // namespace visatec::knowledge
