#include "visatec/knowledge/training.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "visatec/knowledge/contact_sheet.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/knowledge/sim_objects.hpp"
#include "visatec/knowledge/trainable_estimator.hpp"

namespace visatec::knowledge {

namespace {

std::map<std::string, double> scene_declarations(const TrainingSettings& s) {
  const SimObject* object = find_sim_object(s.object);
  const SimBackground* background = find_sim_background(s.background);
  std::map<std::string, double> d = s.render.declarations;
  d["Object"] = object ? object->id : 0;
  d["Background"] = background ? background->id : 1;
  d["Clutter"] = 0;
  // workplace.pov places the object by ObjectX, ObjectY and ObjectYaw.
  const Eigen::Matrix3d R = s.wMo.rotation_matrix();
  d["ObjectX"] = s.wMo.translation.x();
  d["ObjectY"] = s.wMo.translation.y();
  d["ObjectYaw"] = std::atan2(R(1, 0), R(0, 0));
  return d;
}

bool same_camera(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && cv::norm(a.camera_matrix - b.camera_matrix) < 1e-9;
}

std::vector<std::string> wanted_estimators(const TrainingSettings& s) {
  return s.estimators.empty() ? s.catalog.names() : s.estimators;
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) throw KnowledgeError("cannot write '" + file.string() + "'");
}

cv::Mat read_png(const std::filesystem::path& file) {
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw KnowledgeError("knowledge base image '" + file.string() + "' cannot be read");
  return image;
}

LabelledView labelled(const KnowledgeBase& base, const KnowledgeView& v, cv::Mat image) {
  LabelledView l;
  l.id = v.id;
  l.image = std::move(image);
  l.camera = base.camera;
  l.camera.wMc = v.wMc;
  l.cMo = v.cMo;
  l.label = v.label;
  return l;
}

// The render at the base's optimal view, for the in-plane estimators (seed
// 6.2: the 2D algorithm is trained there); none while no view is chosen. Its
// id is `id`, the number after the last training view's: it is none of them.
std::vector<LabelledView> optimal_view_of(const KnowledgeBase& base, const std::filesystem::path& folder,
                                          std::size_t id) {
  if (!base.optimal_view) return {};
  LabelledView l;
  l.id = id;
  l.image = read_png(folder / base.optimal_view->image);
  l.camera = base.camera;
  l.camera.wMc = base.optimal_wMc();
  l.cMo = l.camera.wMc->inverse() * base.wMo;
  l.label = base.optimal_view->label;
  l.optimal = true;
  return {l};
}

}  // namespace

std::string check_training_settings(const TrainingSettings& s, std::string* which) {
  auto fail = [which](const char* field, std::string why) {
    if (which) *which = field;
    return why;
  };
  if (!find_sim_object(s.object)) {
    std::string known;
    for (const auto& o : sim_objects()) known += (known.empty() ? "" : ", ") + o.name;
    return fail("object", "'" + s.object + "' is no sim object (" + known + ")");
  }
  if (!find_sim_background(s.background)) return fail("background", "'" + s.background + "' is no sim background");
  std::error_code error;
  if (!std::filesystem::is_regular_file(s.scene, error))
    return fail("scene", "scene file " + s.scene.string() + " does not exist");
  if (std::string field, why = check_grid(s.grid, &field); !why.empty()) {
    if (which) *which = field;
    return why;
  }
  if (s.knowledge.empty()) return fail("knowledge", "names no folder");
  for (const auto& name : wanted_estimators(s)) {
    if (!s.catalog.contains(name)) {
      std::string known;
      for (const auto& n : s.catalog.names()) known += (known.empty() ? "" : ", ") + n;
      return fail("estimators", "'" + name + "' is no trainable estimator (known: " + known + ")");
    }
  }
  return "";
}

std::unique_ptr<TrainableEstimator> load_estimator(const std::filesystem::path& folder, const std::string& name,
                                                   const EstimatorCatalog& catalog) {
  const KnowledgeBase base = read_knowledge_base(folder);
  const TrainedEstimator* trained = base.find_estimator(name);
  if (!trained)
    throw KnowledgeError("knowledge base '" + folder.string() + "' has no database of estimator '" + name + "'");
  auto estimator = catalog.make(name, base.object);
  estimator->load(folder / trained->database);
  return estimator;
}

void retrain_estimators(const std::filesystem::path& folder, const std::vector<std::string>& names,
                        const EstimatorCatalog& catalog) {
  KnowledgeBase base = read_knowledge_base(folder);
  std::vector<LabelledView> views;
  for (const KnowledgeView& v : base.views) views.push_back(labelled(base, v, read_png(view_image_file(folder, v.id))));
  for (const std::string& name : names) {
    auto found = std::find_if(base.estimators.begin(), base.estimators.end(),
                              [&name](const TrainedEstimator& e) { return e.name == name; });
    if (found == base.estimators.end())
      throw KnowledgeError("knowledge base '" + folder.string() + "' has no database of estimator '" + name + "'");
    auto estimator = catalog.make(name, base.object);
    estimator->train(views);
    if (estimator->in_plane_only()) estimator->train(optimal_view_of(base, folder, base.views.size()));
    const std::filesystem::path file = folder / estimator->database_file();
    const std::filesystem::path partial = folder / (estimator->database_file() + ".partial");
    estimator->save(partial);
    std::filesystem::rename(partial, file);
    found->version = estimator->database_version();
    found->database = estimator->database_file();
  }
  write_knowledge_files(folder, base);
}

void record_optimal_view(const std::filesystem::path& folder, const ViewLabel& view, const cv::Mat& image) {
  KnowledgeBase base = read_knowledge_base(folder);
  std::string field;
  if (const std::string why = check_view_label(view, &field); !why.empty())
    throw KnowledgeError("knowledge base '" + folder.string() + "': the optimal view must lie on the upper half-sphere: " +
                         field + " " + why);
  if (image.empty())
    throw KnowledgeError("knowledge base '" + folder.string() + "': the optimal view's render is empty");
  OptimalView optimal;
  optimal.label = view;
  // The image is whole in place before the manifest names it.
  const std::filesystem::path file = folder / optimal.image;
  const std::filesystem::path partial = folder / (optimal.image + ".partial.png");
  write_png(partial, image);
  std::filesystem::rename(partial, file);
  base.optimal_view = optimal;
  write_knowledge_files(folder, base);
}

TrainingReport train_object(const TrainingSettings& s) {
  if (std::string why = check_training_settings(s); !why.empty())
    throw KnowledgeError("training settings: " + why);
  const SimObject& object = *find_sim_object(s.object);
  const std::filesystem::path folder = s.knowledge;
  const bool existing = std::filesystem::exists(manifest_file(folder));

  KnowledgeBase base;
  if (existing) {
    base = read_knowledge_base(folder);
    const auto declarations = scene_declarations(s);
    auto mismatch = [&folder](const std::string& what) {
      throw KnowledgeError("knowledge base '" + folder.string() + "' was trained with another " + what +
                           ": train into a new folder");
    };
    if (base.object != s.object) mismatch("object ('" + base.object + "')");
    if (!same_camera(base.camera, s.camera)) mismatch("camera");
    if (base.render.scene != std::filesystem::absolute(s.scene).lexically_normal()) mismatch("scene");
    if (base.render.declarations != declarations) mismatch("background or object placement");
    if (base.render.antialias != s.render.antialias_depth || base.render.light_a != s.render.light_a.on ||
        base.render.light_b != s.render.light_b.on)
      mismatch("antialiasing or lights");
  } else {
    if (std::filesystem::exists(folder) && !std::filesystem::is_empty(folder))
      throw KnowledgeError("'" + folder.string() + "' exists and is not a knowledge base (no knowledge.yaml)");
    base.object = s.object;
    base.object_id = object.id;
    base.wMo = s.wMo;
    base.camera = s.camera;
    base.camera.wMc.reset();
    base.camera.distortion.clear();
    base.render.scene = std::filesystem::absolute(s.scene).lexically_normal();
    base.render.declarations = scene_declarations(s);
    base.render.antialias = s.render.antialias_depth;
    base.render.light_a = s.render.light_a.on;
    base.render.light_b = s.render.light_b.on;
  }

  // The views this run adds.
  std::vector<KnowledgeView> added;
  for (const ViewLabel& label : grid_views(s.grid)) {
    bool known = false;
    for (const auto& v : base.views) known = known || same_view(v.label, label);
    for (const auto& v : added) known = known || same_view(v.label, label);
    if (known) continue;
    KnowledgeView v;
    v.id = base.views.size() + added.size();
    v.label = label;
    v.wMc = base.wMo * half_sphere_view(label);
    v.cMo = v.wMc.inverse() * base.wMo;
    added.push_back(v);
  }
  std::vector<std::string> new_estimators;
  for (const auto& name : wanted_estimators(s))
    if (!base.find_estimator(name)) new_estimators.push_back(name);

  TrainingReport report;
  report.rendered = added.size();
  report.views = base.views.size() + added.size();
  for (const auto& e : base.estimators) report.estimators.push_back(e.name);
  for (const auto& e : new_estimators) report.estimators.push_back(e);
  if (added.empty() && new_estimators.empty()) {
    spdlog::info("knowledge base {}: all {} views and estimators are there already", folder.string(), report.views);
    return report;
  }

  const std::filesystem::path absolute = std::filesystem::absolute(folder).lexically_normal();
  const std::filesystem::path temporary =
      absolute.parent_path() / ("." + absolute.filename().string() + ".training-" + std::to_string(::getpid()));
  try {
    std::filesystem::remove_all(temporary);
    if (existing)
      std::filesystem::copy(folder, temporary, std::filesystem::copy_options::recursive);
    std::filesystem::create_directories(temporary / "rgb");

    std::vector<Pose> poses;
    for (const auto& v : added) poses.push_back(v.wMc);
    sim::RenderOptions render = s.render;
    render.declarations = base.render.declarations;
    const std::vector<cv::Mat> images = render_training_views(base.render.scene, base.camera, poses, render, s.progress);
    std::vector<LabelledView> fresh;
    for (std::size_t i = 0; i < added.size(); ++i) {
      write_png(view_image_file(temporary, added[i].id), images[i]);
      fresh.push_back(labelled(base, added[i], images[i]));
    }

    // Estimators trained before learn the new views only; new ones learn all.
    std::vector<LabelledView> old;
    if (!new_estimators.empty())
      for (const auto& v : base.views) old.push_back(labelled(base, v, read_png(view_image_file(folder, v.id))));
    for (const auto& trained : base.estimators) {
      auto estimator = s.catalog.make(trained.name, base.object);
      // An in-plane estimator trained on the optimal view keeps it (the copy
      // holds its database) until the optimal view is chosen again.
      if (estimator->in_plane_only() && base.optimal_view) continue;
      estimator->load(folder / trained.database);
      estimator->train(fresh);
      estimator->save(temporary / trained.database);
    }
    for (const auto& name : new_estimators) {
      auto estimator = s.catalog.make(name, base.object);
      estimator->train(old);
      estimator->train(fresh);
      // The views being added are not in base.views yet: the id follows them too.
      if (estimator->in_plane_only())
        estimator->train(optimal_view_of(base, folder, base.views.size() + added.size()));
      estimator->save(temporary / estimator->database_file());
      base.estimators.push_back({name, estimator->database_version(), estimator->database_file()});
    }

    if (!added.empty()) base.grids.push_back(s.grid);
    base.views.insert(base.views.end(), added.begin(), added.end());
    write_knowledge_files(temporary, base);
    if (s.contact_sheet) {
      std::vector<cv::Mat> all;
      std::vector<ViewLabel> labels;
      for (const auto& v : base.views) {
        all.push_back(read_png(view_image_file(temporary, v.id)));
        labels.push_back(v.label);
      }
      write_png(temporary / "contact_sheet.png", contact_sheet(all, labels));
    }

    // The swap: the old base moves aside only once the new one is complete.
    if (existing) {
      const std::filesystem::path previous = temporary.string() + ".previous";
      std::filesystem::remove_all(previous);
      std::filesystem::rename(folder, previous);
      std::filesystem::rename(temporary, folder);
      std::filesystem::remove_all(previous);
    } else {
      if (std::filesystem::exists(folder)) std::filesystem::remove(folder);  // an empty folder
      if (absolute.has_parent_path()) std::filesystem::create_directories(absolute.parent_path());
      std::filesystem::rename(temporary, folder);
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(temporary, ignored);
    throw;
  }
  spdlog::info("knowledge base {}: {} views ({} new), estimators {}", folder.string(), report.views, report.rendered,
               fmt::join(report.estimators, ", "));
  return report;
}

}  // namespace visatec::knowledge
