// pose.Moments2D, the centring geometry, the semi-random search and the
// search-and-centre supervisor, on analytic cases.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "support/validate_graph.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/nodes/builtin_nodes.hpp"
#include "visatec/pose/moments_2d.hpp"
#include "visatec/servo/centering.hpp"
#include "visatec/servo/search_and_center.hpp"

using namespace visatec;

namespace {

// An anti-aliased filled ellipse, drawn 16x supersampled and averaged down.
cv::Mat ellipse_image(cv::Size size, cv::Point2d centre, cv::Size2d axes, double angle_degrees) {
  const int s = 16;
  cv::Mat big = cv::Mat::zeros(size * s, CV_8U);
  cv::ellipse(big, cv::RotatedRect(cv::Point2f(float((centre.x + 0.5) * s - 0.5), float((centre.y + 0.5) * s - 0.5)),
                                   cv::Size2f(float(axes.width * s), float(axes.height * s)), float(angle_degrees)),
              cv::Scalar(255), cv::FILLED);
  cv::Mat small;
  cv::resize(big, small, size, 0, 0, cv::INTER_AREA);
  return small;
}

// What the supervisor reads each tick: a robot state, an estimate, a camera.
class ViewsNode : public Node {
 public:
  static constexpr Output<RobotState> kState{"state", "the robot"};
  static constexpr Output<ObjectEstimate2D> kEstimate{"estimate", "nothing found"};
  static constexpr Output<CameraModel> kCamera{"camera", "a camera"};
  static NodeSpec spec() { return NodeSpec("test.Views", "fixed views").ports(kState, kEstimate, kCamera); }
  void process(ProcessContext& c) override {
    kState.send(c, RobotState{});
    kEstimate.send(c, ObjectEstimate2D{});
    kCamera.send(c, CameraModel::from_fov(320, 240, 1.0));
  }
};

CameraModel down_camera(double x, double y, double z) {
  CameraModel c = CameraModel::from_fov(320, 240, 60.0 * M_PI / 180.0);
  c.wMc = Pose::from_array({x, y, z, M_PI, 0, 0});
  return c;
}

}  // namespace

TEST_CASE("Moments2D finds the centroid and principal axis of an ellipse") {
  const cv::Mat image = ellipse_image({200, 150}, {83.3, 61.7}, {60, 24}, 30);
  const auto e = pose::estimate_object_moments(image);
  REQUIRE(e.found);
  CHECK(e.position.x == Approx(83.3).margin(0.05));
  CHECK(e.position.y == Approx(61.7).margin(0.05));
  CHECK(e.angle == Approx(30 * M_PI / 180).margin(0.5 * M_PI / 180));
  CHECK(e.confidence == 1.0);
}

TEST_CASE("Moments2D: a quarter turn of the image turns the estimate with it") {
  const cv::Mat image = ellipse_image({160, 160}, {60.2, 90.6}, {50, 20}, 15);
  cv::Mat turned;
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  const auto a = pose::estimate_object_moments(image);
  const auto b = pose::estimate_object_moments(turned);
  CHECK(b.position.x == Approx(159 - a.position.y).margin(1e-6));
  CHECK(b.position.y == Approx(a.position.x).margin(1e-6));
  CHECK(std::remainder(b.angle - a.angle - M_PI / 2, M_PI) == Approx(0).margin(1e-6));
}

TEST_CASE("Moments2D: nothing found, border contact, bad input") {
  CHECK_FALSE(pose::estimate_object_moments(cv::Mat::zeros(100, 100, CV_8U)).found);
  cv::Mat texture(100, 100, CV_8U);
  cv::RNG random(3);
  random.fill(texture, cv::RNG::UNIFORM, 0, 12);  // dark velvet: Otsu alone would find "objects" in it
  CHECK_FALSE(pose::estimate_object_moments(texture).found);
  const auto edge = pose::estimate_object_moments(ellipse_image({100, 100}, {5, 50}, {30, 20}, 0));
  CHECK(edge.found);
  CHECK(edge.confidence == Approx(0.3));
  CHECK_THROWS_WITH(pose::estimate_object_moments(cv::Mat()), Catch::Contains("empty image"));
}

TEST_CASE("centring translation brings the object onto the principal point") {
  for (double tilt : {0.0, 0.1}) {
    CameraModel camera = down_camera(0.05, -0.02, 0.45);
    camera.wMc = *camera.wMc * Pose::from_array({0, 0, 0, tilt, -tilt / 2, 0.2});
    const Eigen::Vector3d object(0.11, 0.04, 0.0);
    const Eigen::Vector3d in_camera = camera.wMc->inverse().transform(object);
    const cv::Point2d pixel = camera.project(in_camera);
    const Eigen::Vector3d move = servo::centering_translation(camera, pixel, 0.0);
    CHECK(move.z() == Approx(0).margin(1e-12));
    CameraModel moved = camera;
    moved.wMc->translation += move;
    const cv::Point2d after = moved.project(moved.wMc->inverse().transform(object));
    CHECK(after.x == Approx(camera.cx()).margin(1e-9));
    CHECK(after.y == Approx(camera.cy()).margin(1e-9));
  }
  CameraModel no_pose = CameraModel::from_fov(320, 240, 1.0);
  CHECK_THROWS_WITH(servo::centering_translation(no_pose, {1, 1}, 0), Catch::Contains("wMc"));
}

TEST_CASE("the semi-random search visits every cell once per round, inside the area") {
  servo::SemiRandomSearch search({-0.2, 0.2, -0.1, 0.1}, 4, 3, 7);
  std::set<std::pair<int, int>> cells;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector2d p = search.next();
    CHECK(p.x() >= -0.2);
    CHECK(p.x() <= 0.2);
    CHECK(p.y() >= -0.1);
    CHECK(p.y() <= 0.1);
    cells.insert({int((p.x() + 0.2) / 0.1), int((p.y() + 0.1) / (0.2 / 3))});
  }
  CHECK(cells.size() == 12);
  servo::SemiRandomSearch again({-0.2, 0.2, -0.1, 0.1}, 4, 3, 7);
  servo::SemiRandomSearch first({-0.2, 0.2, -0.1, 0.1}, 4, 3, 7);
  CHECK(again.next() == first.next());  // deterministic for a seed
}

TEST_CASE("search and centre: reaches the plane, searches, centres in one move, stops") {
  servo::SearchAndCenterOptions options;
  options.search_area = {-0.1, 0.1, -0.1, 0.1};
  servo::SearchAndCenter supervisor(options);
  const Eigen::Vector3d object(0.03, -0.02, 0.0);
  const Pose tMc = Pose::identity();
  RobotState robot;
  robot.wMt = Pose::from_array({0.0, 0.0, 0.6, M_PI, 0, 0});
  int found_at = -1;
  for (int i = 0; i < 30; ++i) {
    CameraModel camera = CameraModel::from_fov(320, 240, 50.0 * M_PI / 180.0);
    camera.wMc = robot.wMt * tMc;
    const Eigen::Vector3d in_camera = camera.wMc->inverse().transform(object);
    const cv::Point2d pixel = camera.project(in_camera);
    ObjectEstimate2D estimate;
    // The object is "seen" only well inside the image.
    if (pixel.x > 20 && pixel.x < 300 && pixel.y > 20 && pixel.y < 220) {
      estimate.found = true;
      estimate.position = pixel;
      estimate.confidence = 1.0;
    }
    servo::ServoDecision d = supervisor.step(robot, estimate, camera);
    if (i == 0) {
      CHECK(d.status.state == servo::ServoState::Search);
      REQUIRE(d.command.kind == RobotCommand::Kind::MoveAbsolute);
      CHECK(d.command.target.translation.z() == Approx(0.45));
    }
    if (d.status.converged) {
      CHECK(d.status.image_error <= 1.0);
      CHECK(found_at >= 0);
      CHECK(i - found_at <= 2);  // one move centres exactly, the next image confirms it
      SUCCEED("converged at iteration " << i);
      return;
    }
    if (d.status.state == servo::ServoState::Center && found_at < 0) found_at = i;
    if (d.command.kind == RobotCommand::Kind::MoveAbsolute) robot.wMt = d.command.target;
  }
  FAIL("did not converge in 30 iterations");
}

TEST_CASE("servo nodes adapt the functions") {
  Registry registry;
  register_builtin_nodes(registry);
  testing::NodeHarness moments(registry, "pose.Moments2D");
  moments.set_input("image", ellipse_image({100, 80}, {40, 30}, {20, 10}, 0));
  moments.process();
  CHECK(moments.output<ObjectEstimate2D>("estimate").position.x == Approx(40).margin(0.05));
  CHECK_THROWS_AS(testing::NodeHarness(registry, "servo.SearchAndCenter", {{"cells", ParamValue(std::int64_t(0))}}),
                  ParamError);
}

TEST_CASE("search: a weak estimate is followed, not answered with a random jump") {
  servo::SearchAndCenterOptions options;
  servo::SearchAndCenter supervisor(options);
  RobotState robot;
  robot.wMt = Pose::from_array({0.0, 0.0, 0.45, M_PI, 0, 0});
  CameraModel camera = CameraModel::from_fov(320, 240, 60.0 * M_PI / 180.0);
  camera.wMc = robot.wMt;
  const Eigen::Vector3d object(0.2, 0.0, 0.0);  // cut by the right border
  ObjectEstimate2D weak;
  weak.found = true;
  weak.confidence = 0.3;
  weak.position = camera.project(camera.wMc->inverse().transform(object));
  servo::ServoDecision d = supervisor.step(robot, weak, camera);
  CHECK(d.status.state == servo::ServoState::Search);
  REQUIRE(d.command.kind == RobotCommand::Kind::MoveAbsolute);
  CHECK(d.command.target.translation.x() == Approx(0.2).margin(1e-9));
  CHECK(d.command.target.translation.y() == Approx(0.0).margin(1e-9));
}

TEST_CASE("servo nodes: visatec validate refuses bad parameters at their line") {
  Registry registry;
  register_builtin_nodes(registry);
  registry.add<ViewsNode>();
  // The supervisor's parameters start on line 7, the log's on line 12, after six spaces.
  auto validate = [&](const std::string& supervisor, const std::string& log = "      path: servo.csv\n") {
    return visatec::test::validate_graph(registry,
                                         "nodes:\n"
                                         "  views: {type: test.Views}\n"
                                         "  supervisor:\n"
                                         "    type: servo.SearchAndCenter\n"
                                         "    inputs: {state: views.state, estimate: views.estimate, camera: views.camera}\n"
                                         "    params:\n" +
                                             supervisor +
                                             "  log:\n"
                                             "    type: servo.Log\n"
                                             "    inputs: {status: supervisor.status}\n"
                                             "    params:\n" +
                                             log);
  };
  const std::string supervisor = "error: node 'supervisor' (servo.SearchAndCenter): parameter ";
  CHECK(validate("      cells: 3\n").empty());
  CHECK_THAT(validate("      search_area: [0.2, -0.2, -0.3, 0.3]\n"),
             Catch::Contains("graph.yaml:7:20: " + supervisor + "'search_area': x_max -0.2") &&
                 Catch::Contains("must be above x_min 0.2"));
  CHECK_THAT(validate("      search_area: [-0.2, 0.2, 0.3, 0.3]\n"),
             Catch::Contains("graph.yaml:7:20: ") && Catch::Contains("y_max 0.3"));
  CHECK_THAT(validate("      search_area: [-0.2, 0.2, 0.3]\n"),
             Catch::Contains("graph.yaml:7:20: ") && Catch::Contains("needs 4 numbers, got 3"));
  CHECK_THAT(validate("      down_rotation: [3.14159, 0]\n"),
             Catch::Contains("graph.yaml:7:22: ") && Catch::Contains("needs 3 numbers, got 2"));
  CHECK_THAT(validate("      reference_height: 0.4\n"
                      "      object_plane_z: 0.5\n"),
             Catch::Contains("graph.yaml:8:23: " + supervisor + "'object_plane_z': must be below reference_height"));
  CHECK_THAT(validate("      seed: -1\n"), Catch::Contains("graph.yaml:7:13: ") && Catch::Contains("seed"));
  CHECK_THAT(validate("      cells: 0\n"), Catch::Contains("graph.yaml:7:14: ") && Catch::Contains("cells"));

  const std::string log = "error: node 'log' (servo.Log): parameter ";
  CHECK_THAT(validate("      cells: 3\n", "      path: servo.csv\n      plot: error.pdf\n"),
             Catch::Contains("graph.yaml:13:13: " + log + "'plot': ") && Catch::Contains("must end in .png or .svg"));
  CHECK_THAT(validate("      cells: 3\n", "      path: " + std::string(VISATEC_SOURCE_DIR) + "\n"),
             Catch::Contains("graph.yaml:12:13: " + log + "'path': ") && Catch::Contains("is a folder"));
  CHECK_THAT(validate("      cells: 3\n", "      plot: error.svg\n"),
             Catch::Contains("graph.yaml:12:7: error: node 'log' (servo.Log) needs parameter 'path'"));
}
