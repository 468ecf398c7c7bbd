#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "knowledge_test_settings.hpp"
#include "support/scratch_files.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/knowledge/sim_objects.hpp"
#include "visatec/sim/sim_error.hpp"

using namespace visatec;
using namespace visatec::knowledge;
namespace fs = std::filesystem;

namespace {

constexpr double kDegree = M_PI / 180.0;

// The centroid of the pixels brighter than 40.
cv::Point2d bright_centroid(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey > 40, true);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

std::string knowledge_error(const fs::path& folder) {
  try {
    read_knowledge_base(folder);
  } catch (const KnowledgeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("training writes a BOP scene folder whose scene_gt matches the sim pose of every view") {
  const auto dir = test::scratch_folder("knowledge/bop_layout");
  auto settings = test::small_training(dir / "socket");
  const TrainingReport report = train_object(settings);
  CHECK(report.views == 4);
  CHECK(report.rendered == 4);
  for (const char* file : {"knowledge.yaml", "scene_gt.json", "scene_camera.json", "ncc_nearest_view.db",
                           "contact_sheet.png", "rgb/000000.png", "rgb/000003.png"})
    CHECK(fs::is_regular_file(dir / "socket" / file));
  CHECK_FALSE(fs::exists(dir / "socket/rgb/000004.png"));

  const KnowledgeBase base = read_knowledge_base(dir / "socket");
  CHECK(base.object == "power_socket");
  CHECK(base.object_id == find_sim_object("power_socket")->id);
  REQUIRE(base.views.size() == 4);
  REQUIRE(base.estimators.size() == 1);
  CHECK(base.estimators[0].name == "ncc_nearest_view");
  const auto expected = grid_views(settings.grid);
  for (std::size_t i = 0; i < base.views.size(); ++i) {
    const KnowledgeView& v = base.views[i];
    CHECK(same_view(v.label, expected[i]));
    // The sim rendered the view from wMc = wMo * oMc; the BOP pose is cMo.
    const Pose cMo = half_sphere_view(expected[i]).inverse();
    CHECK(translation_distance(v.cMo, cMo) < 1e-9);
    CHECK(rotation_distance(v.cMo, cMo) < 1e-9);
  }

  // The BOP files as a BOP tool reads them: row-major R, t in millimetres.
  const auto gt = nlohmann::json::parse(test::read_file(dir / "socket/scene_gt.json"));
  const auto cam = nlohmann::json::parse(test::read_file(dir / "socket/scene_camera.json"));
  const auto& entry = gt["3"][0];
  CHECK(entry["obj_id"] == 1);
  CHECK(entry["cam_t_m2c"][2].get<double>() == Approx(350.0));
  CHECK(cam["3"]["cam_K"][0].get<double>() == Approx(settings.camera.fx()));
  CHECK(cam["3"]["depth_scale"].get<double>() == 1.0);

  // Written and read back the same.
  write_knowledge_files(dir / "copy", base);
  CHECK(test::read_file(dir / "copy/scene_gt.json") == test::read_file(dir / "socket/scene_gt.json"));
  CHECK(test::read_file(dir / "copy/knowledge.yaml") == test::read_file(dir / "socket/knowledge.yaml"));
}

TEST_CASE("projecting points with cam_K, cam_R_m2c and cam_t_m2c lands on the rendered marker within 1 px") {
  const auto dir = test::scratch_folder("knowledge/projection");
  auto settings = test::small_training(dir / "marker", 160, 120);
  settings.scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/marker_sphere.pov";
  settings.grid.theta_to = 40 * kDegree;
  settings.grid.phi_step = 45 * kDegree;
  settings.grid.phi_to = 135 * kDegree;
  settings.estimators = {"ncc_nearest_view"};
  // The marker sphere: once at the reference point, once off it (which tests
  // the rotation, not only the distance).
  for (const Eigen::Vector3d point : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.04, -0.025, 0.015)}) {
    settings.knowledge = dir / (point.norm() == 0 ? "centre" : "offset");
    settings.render.declarations = {
        {"MarkerX", point.x()}, {"MarkerY", point.y()}, {"MarkerZ", point.z()}, {"MarkerRadius", 0.012}};
    train_object(settings);
    const KnowledgeBase base = read_knowledge_base(settings.knowledge);
    const auto gt = read_scene_gt(test::read_file(settings.knowledge / "scene_gt.json"), "scene_gt.json", base.object_id);
    const auto K = read_scene_camera(test::read_file(settings.knowledge / "scene_camera.json"), "scene_camera.json");
    REQUIRE(gt.size() == 12);
    double worst = 0;
    for (const auto& [id, cMo] : gt) {
      const Eigen::Vector3d p = cMo.rotation_matrix() * point + cMo.translation;
      const cv::Vec3d h = K.at(id) * cv::Vec3d(p.x(), p.y(), p.z());
      const cv::Point2d projected(h[0] / h[2], h[1] / h[2]);
      const cv::Point2d seen = bright_centroid(cv::imread(view_image_file(settings.knowledge, id).string()));
      worst = std::max(worst, cv::norm(projected - seen));
    }
    INFO("marker at " << point.transpose() << ": worst " << worst << " px");
    CHECK(worst < 1.0);
  }
}

TEST_CASE("adding views later gives the same knowledge base as training all at once") {
  const auto dir = test::scratch_folder("knowledge/incremental");
  auto all = test::small_training(dir / "all", 80, 60);
  all.grid.theta_to = 40 * kDegree;
  CHECK(train_object(all).rendered == 6);

  auto first = test::small_training(dir / "later", 80, 60);
  CHECK(train_object(first).rendered == 4);
  auto second = first;
  second.grid.theta_to = 40 * kDegree;
  const TrainingReport report = train_object(second);
  CHECK(report.rendered == 2);  // the old views are not redone
  CHECK(report.views == 6);
  // Nothing new: nothing rendered.
  CHECK(train_object(second).rendered == 0);

  for (const char* file : {"scene_gt.json", "scene_camera.json", "ncc_nearest_view.db", "rgb/000005.png",
                           "rgb/000000.png", "contact_sheet.png"}) {
    INFO(file);
    CHECK(test::read_file(dir / "all" / file) == test::read_file(dir / "later" / file));
  }
  const KnowledgeBase a = read_knowledge_base(dir / "all"), b = read_knowledge_base(dir / "later");
  REQUIRE(a.views.size() == b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) CHECK(same_view(a.views[i].label, b.views[i].label));
  CHECK(b.grids.size() == 2);

  SECTION("a base of another object or camera is not extended") {
    auto other = second;
    other.object = "milk_carton";
    CHECK_THROWS_WITH(train_object(other), Catch::Contains("was trained with another object"));
    other = second;
    other.camera = CameraModel::from_fov(80, 60, 50 * kDegree);
    CHECK_THROWS_WITH(train_object(other), Catch::Contains("was trained with another camera"));
  }
}

TEST_CASE("a training run that fails half-way leaves the previous knowledge base intact") {
  const auto dir = test::scratch_folder("knowledge/atomic");
  auto settings = test::small_training(dir / "base", 64, 48);
  train_object(settings);
  const std::string manifest = test::read_file(dir / "base/knowledge.yaml");
  const std::string database = test::read_file(dir / "base/ncc_nearest_view.db");
  auto failing = settings;
  failing.grid.theta_to = 40 * kDegree;
  failing.render.povray = "false";  // exits 1: the render fails
  CHECK_THROWS_AS(train_object(failing), sim::SimError);
  CHECK(test::read_file(dir / "base/knowledge.yaml") == manifest);
  CHECK(test::read_file(dir / "base/ncc_nearest_view.db") == database);
  CHECK_FALSE(fs::exists(dir / "base/rgb/000004.png"));
  // No temporary folder is left behind.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);
  CHECK(read_knowledge_base(dir / "base").views.size() == 4);
}

TEST_CASE("broken knowledge base files are one clear error naming the file") {
  const auto dir = test::scratch_folder("knowledge/broken_files");
  train_object(test::small_training(dir / "base", 64, 48));
  const std::string manifest = test::read_file(dir / "base/knowledge.yaml");
  const std::string gt = test::read_file(dir / "base/scene_gt.json");

  test::write_file(dir / "base/knowledge.yaml", "format: [unclosed");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("not valid YAML"));
  test::write_file(dir / "base/knowledge.yaml", "format: visatec-knowledge\nversion: 9\n");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("version: 9"));
  // A scalar where a section belongs (found by the knowledge_files fuzz target).
  const std::size_t camera = manifest.find("\ncamera:");
  REQUIRE(camera != std::string::npos);
  test::write_file(dir / "base/knowledge.yaml", manifest.substr(0, camera) + "\ncamera: 3\nunused:" +
                                                    manifest.substr(camera + std::string("\ncamera:").size()));
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("camera") &&
                                                Catch::Contains("is not a map"));
  // Another object id than scene_gt.json holds: both files are named (knowledge_files fuzz target).
  const std::size_t id = manifest.find("  id: ");
  REQUIRE(id != std::string::npos);
  test::write_file(dir / "base/knowledge.yaml", manifest.substr(0, id) + "  id: 77\n  unused: " + manifest.substr(id + 6));
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("scene_gt.json") && Catch::Contains("obj_id 77") &&
                                                Catch::Contains("the object.id of") && Catch::Contains("knowledge.yaml"));
  test::write_file(dir / "base/knowledge.yaml", manifest);

  test::write_file(dir / "base/scene_gt.json", gt.substr(0, gt.size() / 2));
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("scene_gt.json") && Catch::Contains("not valid JSON"));
  test::write_file(dir / "base/scene_gt.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [1, 0, 0], "cam_t_m2c": [0, 0, 1]}]})");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("scene_gt.json") && Catch::Contains("cam_R_m2c"));
  test::write_file(dir / "base/scene_gt.json", gt);

  fs::remove(dir / "base/scene_camera.json");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("scene_camera.json") && Catch::Contains("cannot be opened"));
  CHECK_THAT(knowledge_error(dir / "nowhere"), Catch::Contains("knowledge.yaml") && Catch::Contains("cannot be opened"));
}

TEST_CASE("training settings are checked before anything is rendered") {
  const auto dir = test::scratch_folder("knowledge/settings");
  auto s = test::small_training(dir / "base");
  std::string which;
  s.object = "teapot";
  CHECK_THAT(check_training_settings(s, &which), Catch::Contains("'teapot' is no sim object"));
  CHECK(which == "object");
  s = test::small_training(dir / "base");
  s.scene = dir / "none.pov";
  CHECK_THAT(check_training_settings(s, &which), Catch::Contains("does not exist"));
  CHECK(which == "scene");
  s = test::small_training(dir / "base");
  s.grid.phi_step = -1;
  CHECK(!check_training_settings(s, &which).empty());
  CHECK(which == "phi_step");
  CHECK_THROWS_AS(train_object(s), KnowledgeError);
  CHECK_FALSE(fs::exists(dir / "base"));
  for (const auto& object : sim_objects()) {
    s = test::small_training(dir / "base");
    s.object = object.name;
    CHECK(check_training_settings(s).empty());
  }
}

TEST_CASE("knowledge.yaml keeps the scene relative to the base, so a base moves with its checkout") {
  const fs::path dir = test::scratch_folder("knowledge/relative_scene");
  const fs::path source = fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket";
  KnowledgeBase base = read_knowledge_base(source);
  CHECK(base.render.scene.is_absolute());
  CHECK(fs::equivalent(base.render.scene, fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov"));
  fs::create_directories(dir / "a" / "b");
  base.render.scene = dir / "scene.pov";
  write_knowledge_files(dir / "a" / "b", base);
  CHECK(test::read_file(dir / "a" / "b" / "knowledge.yaml").find("scene: ../../scene.pov") != std::string::npos);
}

// Found by the knowledge_files fuzz target: a map or a scalar where
// knowledge.yaml has a list of maps was yaml-cpp's InvalidNode, naming no file.
TEST_CASE("a knowledge.yaml with a map where a list belongs is one error naming the file") {
  const auto dir = test::scratch_folder("knowledge/manifest_lists");
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", dir / "base",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::string manifest = test::read_file(dir / "base/knowledge.yaml");
  REQUIRE(knowledge_error(dir / "base").empty());
  const auto with = [&](const std::string& key, const std::string& value) {
    const auto begin = manifest.find("\n" + key + ":") + 1;
    auto end = manifest.find('\n', begin);
    while (end + 1 < manifest.size() && manifest[end + 1] == ' ') end = manifest.find('\n', end + 1);
    test::write_file(dir / "base/knowledge.yaml", manifest.substr(0, begin) + key + ": " + value + manifest.substr(end));
    return knowledge_error(dir / "base");
  };
  for (const std::string key : {"grids", "estimators", "views"}) {
    CHECK_THAT(with(key, "{a: 1}"), Catch::Contains("knowledge.yaml") && Catch::Contains(key + ": is not a list"));
    CHECK_THAT(with(key, "[5]"), Catch::Contains("knowledge.yaml") && Catch::Contains(key + "[0]: is not a map"));
  }
}

TEST_CASE("the optimal view between the training views goes round knowledge.yaml; version 1's is dropped") {
  const auto dir = test::scratch_folder("knowledge/optimal_view");
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", dir / "base",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  KnowledgeBase base = read_knowledge_base(dir / "base");
  REQUIRE(!base.optimal_view);
  base.optimal_view = OptimalView{{5 * kDegree, 365 * kDegree, -0.2, 0.41}, "optimal_view.png"};
  write_knowledge_files(dir / "base", base);
  const std::string manifest = test::read_file(dir / "base/knowledge.yaml");
  CHECK(manifest.find("version: 2\n") != std::string::npos);
  const KnowledgeBase read = read_knowledge_base(dir / "base");
  REQUIRE(read.optimal_view);
  CHECK(read.optimal_view->label.theta == base.optimal_view->label.theta);
  CHECK(read.optimal_view->label.phi == base.optimal_view->label.phi);
  CHECK(read.optimal_view->label.roll == base.optimal_view->label.roll);
  CHECK(read.optimal_view->label.distance == base.optimal_view->label.distance);
  CHECK(read.optimal_view->image == "optimal_view.png");
  CHECK(rotation_distance(read.optimal_wMc(), base.wMo * half_sphere_view(base.optimal_view->label)) < 1e-12);
  write_knowledge_files(dir / "base", read);
  CHECK(test::read_file(dir / "base/knowledge.yaml") == manifest);  // byte for byte
  KnowledgeBase none = read;
  none.optimal_view.reset();
  CHECK_THROWS_WITH(none.optimal_wMc(), Catch::Contains("no optimal view"));

  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = manifest;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    test::write_file(dir / "base/knowledge.yaml", text);
  };
  const std::string line = manifest.substr(manifest.find("optimal_view:"),
                                           manifest.find('\n', manifest.find("optimal_view:")) - manifest.find("optimal_view:"));
  // Version 1 named a training view: read as not chosen yet.
  with("version: 2\n", "version: 1\n");
  {
    std::string text = test::read_file(dir / "base/knowledge.yaml");
    text.replace(text.find(line), line.size(), "optimal_view: 2");
    test::write_file(dir / "base/knowledge.yaml", text);
  }
  CHECK(!read_knowledge_base(dir / "base").optimal_view);
  CHECK(read_knowledge_base(dir / "base").views.size() == 4);
  // Version 2 with a view's number, or a broken view: one error naming the file and the field.
  with(line, "optimal_view: 2");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("optimal_view: is not a map"));
  with(line, "optimal_view: {theta: 2.0, phi: 0, roll: 0, distance: 0.4, image: optimal_view.png}");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("optimal_view.theta"));
  with(line, "optimal_view: {theta: 0.1, phi: .nan, roll: 0, distance: 0.4, image: optimal_view.png}");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("optimal_view.phi"));
  with(line, "optimal_view: {theta: 0.1, phi: 0, roll: 0, distance: 0, image: optimal_view.png}");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("optimal_view.distance"));
  with(line, "optimal_view: {theta: 0.1, phi: 0, roll: 0, distance: 0.4, image: ../elsewhere.png}");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("optimal_view.image"));
  with(line, "optimal_view: {theta: 0.1, phi: 0, distance: 0.4, image: optimal_view.png}");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("optimal_view.roll: is missing"));
  with("version: 2\n", "version: 3\n");
  CHECK_THAT(knowledge_error(dir / "base"), Catch::Contains("knowledge.yaml") && Catch::Contains("version: 3"));
}
