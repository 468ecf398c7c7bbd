#pragma once
// The object knowledge base on disk, one BOP scene folder (BOP toolkit's
// dataset format) so that standard tools read it:
//
//   rgb/NNNNNN.png        the training views
//   scene_camera.json     per view: cam_K (row-major 3x3), depth_scale, cam_R_w2c, cam_t_w2c (mm)
//   scene_gt.json         per view: [{cam_R_m2c (row-major 3x3), cam_t_m2c (mm), obj_id}]
//   knowledge.yaml        the manifest: object, scene, camera, render settings, the
//                         grids trained, the views' labels, the estimators and
//                         their database files, the optimal view once chosen
//   optimal_view.png      the render at the optimal view, once chosen (a view
//                         between the training views: the in-plane estimators
//                         are trained on it)
//   <estimator>.db        each estimator's versioned database (database_file.hpp)
//   contact_sheet.png     the training views at a glance
//
// BOP's units: millimetres for translations. Everything read back is checked;
// a malformed file is one KnowledgeError naming it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/knowledge/view_grid.hpp"

namespace visatec::knowledge {

inline constexpr const char* kKnowledgeFormat = "visatec-knowledge";
// Version 2: the optimal view is a pose between the training views (theta,
// phi, roll, distance and its render), no longer a training view's number.
// A version 1 manifest is read with its optimal view dropped (a warning says
// so): choose it again (knowledge.Train optimal_view: true).
inline constexpr int kKnowledgeVersion = 2;

struct KnowledgeView {
  std::size_t id = 0;
  ViewLabel label;
  Pose cMo;  // the object in the camera
  Pose wMc;  // the camera in the world
};

// The optimal view of seed 6.1.2: a view on the half-sphere between the
// training views (pose::find_optimal_view), with its render.
struct OptimalView {
  ViewLabel label;
  std::string image = "optimal_view.png";  // file name in the knowledge base's folder
};

struct TrainedEstimator {
  std::string name;
  std::uint32_t version = 0;
  std::string database;  // file name in the knowledge base's folder
};

// How the views were rendered; a later training run must match it.
struct RenderSettings {
  std::filesystem::path scene;  // absolute in memory; knowledge.yaml holds it relative to the base's folder
  std::map<std::string, double> declarations;  // Object, Background, ...
  int antialias = 0;
  bool light_a = true;
  bool light_b = true;
};

struct KnowledgeBase {
  std::string object;
  int object_id = 0;
  Pose wMo;             // the object (its reference point) in the world
  CameraModel camera;   // the training camera's intrinsics
  RenderSettings render;
  std::vector<ViewGrid> grids;   // one per training run that added views
  std::vector<KnowledgeView> views;
  std::vector<TrainedEstimator> estimators;
  std::optional<OptimalView> optimal_view;

  const TrainedEstimator* find_estimator(const std::string& name) const;
  // The camera at the optimal view (wMc = wMo * half_sphere_view(label)).
  // Throws KnowledgeError when the base has none.
  Pose optimal_wMc() const;
  // The view whose (theta, phi) is nearest on the sphere; nullptr when empty.
  const KnowledgeView* nearest_view(double theta, double phi) const;
};

std::filesystem::path manifest_file(const std::filesystem::path& folder);
std::filesystem::path view_image_file(const std::filesystem::path& folder, std::size_t id);

// knowledge.yaml, scene_gt.json and scene_camera.json (not the images).
void write_knowledge_files(const std::filesystem::path& folder, const KnowledgeBase& base);
// Reads and cross-checks the three files. Throws KnowledgeError naming the file.
KnowledgeBase read_knowledge_base(const std::filesystem::path& folder);

// BOP scene_gt.json / scene_camera.json alone (for tests and tools).
std::string scene_gt_json(const KnowledgeBase& base);
std::string scene_camera_json(const KnowledgeBase& base);
// Poses cMo by view id from scene_gt.json text; `source` names it in errors.
// obj_id_origin says where obj_id comes from, for the error when a view lacks it.
std::map<std::size_t, Pose> read_scene_gt(const std::string& text, const std::string& source, int obj_id,
                                          const std::string& obj_id_origin = "");
// cam_K by view id from scene_camera.json text.
std::map<std::size_t, cv::Matx33d> read_scene_camera(const std::string& text, const std::string& source);

}  // namespace visatec::knowledge
