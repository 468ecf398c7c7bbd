#include "visatec/knowledge/knowledge_base.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "visatec/knowledge/knowledge_error.hpp"

namespace visatec::knowledge {

namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw KnowledgeError("knowledge base file '" + file.string() + "' cannot be opened (missing?)");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw KnowledgeError("knowledge base file '" + file.string() + "' cannot be written");
}

// Rounded well below any measurement (1e-12 in a rotation, 1e-9 mm), so that a
// pose read back and written again gives the same text as the pose computed
// afresh: an extended base then equals one trained at once, byte for byte.
double rounded(double value, double unit) { return std::round(value / unit) * unit + 0.0; }

json rotation_json(const Eigen::Matrix3d& r) {
  json a = json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.push_back(rounded(r(i, j), 1e-12));
  return a;
}
json millimetres_json(const Eigen::Vector3d& t) {
  return json::array({rounded(t.x() * 1000, 1e-9), rounded(t.y() * 1000, 1e-9), rounded(t.z() * 1000, 1e-9)});
}

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& why) {
  throw KnowledgeError("knowledge base file '" + source + "': " + where + ": " + why);
}

std::vector<double> numbers(const json& j, const std::string& source, const std::string& where, std::size_t count) {
  if (!j.is_array() || j.size() != count) fail(source, where, "is not a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const auto& x : j) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) fail(source, where, "holds something that is not a number");
    out.push_back(x.get<double>());
  }
  return out;
}

json parse_json(const std::string& text, const std::string& source) {
  try {
    json j = json::parse(text);
    if (!j.is_object()) fail(source, "top level", "is not an object of views");
    return j;
  } catch (const json::exception& e) {
    throw KnowledgeError("knowledge base file '" + source + "': not valid JSON: " + e.what());
  }
}

std::size_t view_key(const std::string& key, const std::string& source) {
  if (key.empty() || key.size() > 12 || key.find_first_not_of("0123456789") != std::string::npos)
    fail(source, "key '" + key + "'", "is not a view number");
  return std::size_t(std::stoull(key));
}

// yaml-cpp reads with the key path, so every error names the field.
template <class T>
T yaml_value(const YAML::Node& node, const std::string& source, const std::string& where) {
  if (!node) fail(source, where, "is missing");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(source, where, "has the wrong type");
  }
}

YAML::Node yaml_child(const YAML::Node& node, const char* key, const std::string& source, const std::string& where) {
  if (!node.IsMap()) fail(source, where, "is not a map");
  YAML::Node child = node[key];
  if (!child) fail(source, where.empty() ? key : where + "." + key, "is missing");
  return child;
}

// A section looked up by key (object, camera, render): a scalar written there
// would make yaml-cpp throw BadSubscript, naming no file.
YAML::Node yaml_map(const YAML::Node& node, const char* key, const std::string& source) {
  YAML::Node map = yaml_child(node, key, source, "");
  if (!map.IsMap()) fail(source, key, "is not a map");
  return map;
}

// A list of maps (grids, estimators, views): yaml-cpp throws its own
// InvalidNode or BadSubscript, naming no file, for an entry looked up in a map
// written where the list belongs or for a key looked up in a scalar entry.
YAML::Node yaml_list(const YAML::Node& node, const char* key, const std::string& source) {
  YAML::Node list = yaml_child(node, key, source, "");
  if (!list.IsSequence()) fail(source, key, "is not a list");
  for (std::size_t i = 0; i < list.size(); ++i)
    if (!list[i].IsMap()) fail(source, std::string(key) + "[" + std::to_string(i) + "]", "is not a map");
  return list;
}

// A view label's keys, inside an open map of knowledge.yaml.
void emit_label(YAML::Emitter& y, const ViewLabel& label) {
  y << YAML::Key << "theta" << YAML::Value << label.theta << YAML::Key << "phi" << YAML::Value << label.phi
    << YAML::Key << "roll" << YAML::Value << label.roll << YAML::Key << "distance" << YAML::Value << label.distance;
}

// A view label from the map `node` of `source`, its fields named `where`.theta and so on.
ViewLabel read_label(const YAML::Node& node, const std::string& source, const std::string& where) {
  ViewLabel label;
  label.theta = yaml_value<double>(node["theta"], source, where + ".theta");
  label.phi = yaml_value<double>(node["phi"], source, where + ".phi");
  label.roll = yaml_value<double>(node["roll"], source, where + ".roll");
  label.distance = yaml_value<double>(node["distance"], source, where + ".distance");
  return label;
}

}  // namespace

const TrainedEstimator* KnowledgeBase::find_estimator(const std::string& name) const {
  for (const auto& e : estimators)
    if (e.name == name) return &e;
  return nullptr;
}

const KnowledgeView* KnowledgeBase::nearest_view(double theta, double phi) const {
  const KnowledgeView* best = nullptr;
  double best_angle = 0;
  const Eigen::Vector3d n = view_direction({theta, phi});
  for (const auto& v : views) {
    const Eigen::Vector3d m = view_direction(v.label);
    const double angle = std::acos(std::clamp(n.dot(m), -1.0, 1.0));
    if (!best || angle < best_angle - 1e-12) best = &v, best_angle = angle;
  }
  return best;
}

Pose KnowledgeBase::optimal_wMc() const {
  if (!optimal_view) throw KnowledgeError("the knowledge base of '" + object + "' has no optimal view yet");
  return wMo * half_sphere_view(optimal_view->label);
}

std::filesystem::path manifest_file(const std::filesystem::path& folder) { return folder / "knowledge.yaml"; }

std::filesystem::path view_image_file(const std::filesystem::path& folder, std::size_t id) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.png", id);
  return folder / "rgb" / name;
}

std::string scene_gt_json(const KnowledgeBase& base) {
  json j = json::object();
  for (const auto& v : base.views)
    j[std::to_string(v.id)] = json::array({{{"cam_R_m2c", rotation_json(v.cMo.rotation_matrix())},
                                            {"cam_t_m2c", millimetres_json(v.cMo.translation)},
                                            {"obj_id", base.object_id}}});
  return j.dump(1) + "\n";
}

std::string scene_camera_json(const KnowledgeBase& base) {
  json j = json::object();
  json K = json::array();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) K.push_back(base.camera.camera_matrix(i, k));
  for (const auto& v : base.views) {
    const Pose cMw = v.wMc.inverse();
    j[std::to_string(v.id)] = {{"cam_K", K},
                               {"depth_scale", 1.0},
                               {"cam_R_w2c", rotation_json(cMw.rotation_matrix())},
                               {"cam_t_w2c", millimetres_json(cMw.translation)}};
  }
  return j.dump(1) + "\n";
}

std::map<std::size_t, Pose> read_scene_gt(const std::string& text, const std::string& source, int obj_id,
                                          const std::string& obj_id_origin) {
  std::map<std::size_t, Pose> poses;
  const json root = parse_json(text, source);
  for (const auto& [key, entries] : root.items()) {
    const std::size_t id = view_key(key, source);
    if (!entries.is_array()) fail(source, "view " + key, "is not a list of objects");
    bool found = false;
    for (const auto& e : entries) {
      if (!e.is_object() || !e.contains("obj_id") || !e["obj_id"].is_number_integer())
        fail(source, "view " + key, "has an entry without obj_id");
      if (e["obj_id"].get<int>() != obj_id) continue;
      if (!e.contains("cam_R_m2c") || !e.contains("cam_t_m2c")) fail(source, "view " + key, "lacks cam_R_m2c or cam_t_m2c");
      const auto r = numbers(e["cam_R_m2c"], source, "view " + key + ".cam_R_m2c", 9);
      const auto t = numbers(e["cam_t_m2c"], source, "view " + key + ".cam_t_m2c", 3);
      Eigen::Matrix3d R;
      R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
      if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
        fail(source, "view " + key + ".cam_R_m2c", "is not a rotation");
      Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
      m.linear() = R;
      m.translation() = Eigen::Vector3d(t[0], t[1], t[2]) / 1000.0;
      poses[id] = Pose::from_isometry(m);
      found = true;
    }
    if (!found)
      fail(source, "view " + key,
           "has no entry for obj_id " + std::to_string(obj_id) +
               (obj_id_origin.empty() ? std::string() : " (" + obj_id_origin + ")"));
  }
  return poses;
}

std::map<std::size_t, cv::Matx33d> read_scene_camera(const std::string& text, const std::string& source) {
  std::map<std::size_t, cv::Matx33d> cameras;
  const json root = parse_json(text, source);
  for (const auto& [key, entry] : root.items()) {
    const std::size_t id = view_key(key, source);
    if (!entry.is_object() || !entry.contains("cam_K")) fail(source, "view " + key, "lacks cam_K");
    const auto k = numbers(entry["cam_K"], source, "view " + key + ".cam_K", 9);
    cameras[id] = cv::Matx33d(k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8]);
  }
  return cameras;
}

void write_knowledge_files(const std::filesystem::path& folder, const KnowledgeBase& base) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << kKnowledgeFormat;
  y << YAML::Key << "version" << YAML::Value << kKnowledgeVersion;
  y << YAML::Key << "object" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << base.object
    << YAML::Key << "id" << YAML::Value << base.object_id << YAML::Key << "wMo" << YAML::Value << YAML::Flow;
  y << YAML::BeginSeq;
  for (double x : base.wMo.to_array()) y << x;
  y << YAML::EndSeq << YAML::EndMap;
  y << YAML::Key << "camera" << YAML::Value << YAML::BeginMap << YAML::Key << "width" << YAML::Value
    << base.camera.width << YAML::Key << "height" << YAML::Value << base.camera.height << YAML::Key
    << "camera_matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) y << base.camera.camera_matrix(i, k);
  y << YAML::EndSeq << YAML::EndMap;
  // The scene relative to the base's folder, so that a base moves with its
  // checkout (a committed test base, a copied project).
  const std::filesystem::path scene =
      base.render.scene.is_absolute()
          ? base.render.scene.lexically_relative(std::filesystem::absolute(folder).lexically_normal())
          : base.render.scene;
  y << YAML::Key << "render" << YAML::Value << YAML::BeginMap << YAML::Key << "scene" << YAML::Value
    << (scene.empty() ? base.render.scene : scene).string() << YAML::Key << "declarations" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [name, value] : base.render.declarations) y << YAML::Key << name << YAML::Value << value;
  y << YAML::EndMap << YAML::Key << "antialias" << YAML::Value << base.render.antialias << YAML::Key << "light_a"
    << YAML::Value << base.render.light_a << YAML::Key << "light_b" << YAML::Value << base.render.light_b
    << YAML::EndMap;
  y << YAML::Key << "grids" << YAML::Value << YAML::BeginSeq;
  for (const auto& g : base.grids)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "theta_from" << YAML::Value << g.theta_from << YAML::Key
      << "theta_to" << YAML::Value << g.theta_to << YAML::Key << "theta_step" << YAML::Value << g.theta_step
      << YAML::Key << "phi_from" << YAML::Value << g.phi_from << YAML::Key << "phi_to" << YAML::Value << g.phi_to
      << YAML::Key << "phi_step" << YAML::Value << g.phi_step << YAML::Key << "distance" << YAML::Value
      << g.distance << YAML::Key << "roll" << YAML::Value << g.roll << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "estimators" << YAML::Value << YAML::BeginSeq;
  for (const auto& e : base.estimators)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << e.name << YAML::Key << "version"
      << YAML::Value << e.version << YAML::Key << "database" << YAML::Value << e.database << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "optimal_view" << YAML::Value;
  if (base.optimal_view) {
    const OptimalView& o = *base.optimal_view;
    y << YAML::Flow << YAML::BeginMap;
    emit_label(y, o.label);
    y << YAML::Key << "image" << YAML::Value << o.image << YAML::EndMap;
  } else {
    y << YAML::Null;
  }
  y << YAML::Key << "views" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : base.views) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << v.id;
    emit_label(y, v.label);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  std::filesystem::create_directories(folder);
  write_text(manifest_file(folder),
             "# The object knowledge base (visatec nodes/knowledge/README.md); angles in radians, metres.\n" +
                 std::string(y.c_str()) + "\n");
  write_text(folder / "scene_gt.json", scene_gt_json(base));
  write_text(folder / "scene_camera.json", scene_camera_json(base));
}

KnowledgeBase read_knowledge_base(const std::filesystem::path& folder) {
  const std::filesystem::path file = manifest_file(folder);
  const std::string source = file.string();
  YAML::Node root;
  try {
    root = YAML::Load(read_text(file));
  } catch (const YAML::Exception& e) {
    throw KnowledgeError("knowledge base file '" + source + "': not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) fail(source, "top level", "is not a map");
  if (yaml_value<std::string>(root["format"], source, "format") != kKnowledgeFormat)
    fail(source, "format", std::string("is not ") + kKnowledgeFormat);
  const int version = yaml_value<int>(root["version"], source, "version");
  if (version != kKnowledgeVersion && version != 1)
    fail(source, "version", std::to_string(version) + ", this build reads versions 1 and " + std::to_string(kKnowledgeVersion));
  KnowledgeBase base;
  const YAML::Node object = yaml_map(root, "object", source);
  base.object = yaml_value<std::string>(object["name"], source, "object.name");
  base.object_id = yaml_value<int>(object["id"], source, "object.id");
  const auto wMo = yaml_value<std::vector<double>>(object["wMo"], source, "object.wMo");
  if (wMo.size() != 6) fail(source, "object.wMo", "is not 6 numbers");
  base.wMo = Pose::from_array({wMo[0], wMo[1], wMo[2], wMo[3], wMo[4], wMo[5]});
  const YAML::Node camera = yaml_map(root, "camera", source);
  base.camera.width = yaml_value<int>(camera["width"], source, "camera.width");
  base.camera.height = yaml_value<int>(camera["height"], source, "camera.height");
  const auto K = yaml_value<std::vector<double>>(camera["camera_matrix"], source, "camera.camera_matrix");
  if (K.size() != 9) fail(source, "camera.camera_matrix", "is not 9 numbers");
  base.camera.camera_matrix = cv::Matx33d(K[0], K[1], K[2], K[3], K[4], K[5], K[6], K[7], K[8]);
  const YAML::Node render = yaml_map(root, "render", source);
  base.render.scene = yaml_value<std::string>(render["scene"], source, "render.scene");
  if (base.render.scene.is_relative())
    base.render.scene = (std::filesystem::absolute(folder) / base.render.scene).lexically_normal();
  base.render.declarations =
      yaml_value<std::map<std::string, double>>(render["declarations"], source, "render.declarations");
  base.render.antialias = yaml_value<int>(render["antialias"], source, "render.antialias");
  base.render.light_a = yaml_value<bool>(render["light_a"], source, "render.light_a");
  base.render.light_b = yaml_value<bool>(render["light_b"], source, "render.light_b");
  const YAML::Node grids = yaml_list(root, "grids", source);
  for (std::size_t i = 0; i < grids.size(); ++i) {
    const std::string where = "grids[" + std::to_string(i) + "]";
    const YAML::Node g = grids[i];
    ViewGrid grid;
    grid.theta_from = yaml_value<double>(g["theta_from"], source, where + ".theta_from");
    grid.theta_to = yaml_value<double>(g["theta_to"], source, where + ".theta_to");
    grid.theta_step = yaml_value<double>(g["theta_step"], source, where + ".theta_step");
    grid.phi_from = yaml_value<double>(g["phi_from"], source, where + ".phi_from");
    grid.phi_to = yaml_value<double>(g["phi_to"], source, where + ".phi_to");
    grid.phi_step = yaml_value<double>(g["phi_step"], source, where + ".phi_step");
    grid.distance = yaml_value<double>(g["distance"], source, where + ".distance");
    grid.roll = yaml_value<double>(g["roll"], source, where + ".roll");
    base.grids.push_back(grid);
  }
  const YAML::Node estimators = yaml_list(root, "estimators", source);
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    const std::string where = "estimators[" + std::to_string(i) + "]";
    TrainedEstimator e;
    e.name = yaml_value<std::string>(estimators[i]["name"], source, where + ".name");
    e.version = yaml_value<std::uint32_t>(estimators[i]["version"], source, where + ".version");
    e.database = yaml_value<std::string>(estimators[i]["database"], source, where + ".database");
    if (e.database.find('/') != std::string::npos) fail(source, where + ".database", "must be a file name in the folder");
    base.estimators.push_back(e);
  }
  if (root["optimal_view"] && !root["optimal_view"].IsNull()) {
    const YAML::Node o = root["optimal_view"];
    if (version == 1) {
      // A training view's number: the optimal view lay on the grid then.
      yaml_value<std::size_t>(o, source, "optimal_view");
      spdlog::warn("knowledge base file '{}': version 1's optimal view is a training view; this build chooses it "
                   "between the training views and reads it as not chosen yet (train with optimal_view: true again)",
                   source);
    } else {
      if (!o.IsMap()) fail(source, "optimal_view", "is not a map (theta, phi, roll, distance, image) or ~");
      OptimalView view;
      view.label = read_label(o, source, "optimal_view");
      view.image = yaml_value<std::string>(o["image"], source, "optimal_view.image");
      std::string field;
      if (const std::string why = check_view_label(view.label, &field); !why.empty())
        fail(source, "optimal_view." + field, why);
      if (view.image.empty() || view.image.find('/') != std::string::npos)
        fail(source, "optimal_view.image", "must be a file name in the folder");
      base.optimal_view = view;
    }
  }

  const std::string gt_source = (folder / "scene_gt.json").string();
  const std::string camera_source = (folder / "scene_camera.json").string();
  const auto poses = read_scene_gt(read_text(folder / "scene_gt.json"), gt_source, base.object_id,
                                   "the object.id of " + source);
  const auto cameras = read_scene_camera(read_text(folder / "scene_camera.json"), camera_source);
  const YAML::Node views = yaml_list(root, "views", source);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string where = "views[" + std::to_string(i) + "]";
    KnowledgeView v;
    v.id = yaml_value<std::size_t>(views[i]["id"], source, where + ".id");
    if (v.id != i) fail(source, where + ".id", "is " + std::to_string(v.id) + ", expected " + std::to_string(i));
    v.label = read_label(views[i], source, where);
    const auto pose = poses.find(v.id);
    if (pose == poses.end()) fail(gt_source, "view " + std::to_string(v.id), "is missing");
    if (!cameras.count(v.id)) fail(camera_source, "view " + std::to_string(v.id), "is missing");
    v.cMo = pose->second;
    v.wMc = base.wMo * v.cMo.inverse();
    base.views.push_back(v);
  }
  if (poses.size() != base.views.size())
    fail(gt_source, "top level", "has " + std::to_string(poses.size()) + " views, " + source + " lists " +
                                     std::to_string(base.views.size()));
  return base;
}

}  // namespace visatec::knowledge
