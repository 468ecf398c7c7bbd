#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "visatec/knowledge/view_coordinates.hpp"
#include "visatec/demonstrator/supervisor.hpp"

using namespace visatec;
using namespace visatec::demonstrator;

namespace {

constexpr double kDegree = M_PI / 180.0;

// A scripted world: the object at wMo, a camera on the tool at tMc, and an
// estimator that sees the object when its reference point is in the image and
// reports cMo (with optional noise) at confidence 0.9.
struct World {
  Pose wMo = Pose::from_array({0.08, -0.05, 0.03, 0, 0, 0.4});
  Pose tMc = Pose::from_array({0.03, -0.02, 0.06, 0, 0, 0.05});
  CameraModel intrinsics = CameraModel::from_fov(320, 240, 60 * kDegree);
  std::mt19937 random{3};
  double noise_deg = 0.0;

  CameraModel camera(const RobotState& robot) const {
    CameraModel c = intrinsics;
    c.wMc = robot.wMt * tMc;
    return c;
  }
  ObjectHypotheses see(const CameraModel& camera) {
    ObjectHypotheses out;
    Pose cMo = camera.wMc->inverse() * wMo;
    const Eigen::Vector3d& p = cMo.translation;
    if (p.z() <= 0) return out;
    const double u = camera.fx() * p.x() / p.z() + camera.cx(), v = camera.fy() * p.y() / p.z() + camera.cy();
    if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) return out;
    if (noise_deg > 0) {
      std::normal_distribution<double> n(0.0, 1.0);
      const Eigen::Vector3d axis(n(random), n(random), n(random));
      Eigen::Isometry3d noisy = cMo.to_isometry();
      noisy.linear() = noisy.linear() * Eigen::AngleAxisd(noise_deg * kDegree * n(random), axis.normalized()).toRotationMatrix();
      cMo = Pose::from_isometry(noisy);
    }
    ObjectHypothesis h;
    h.object = "power_socket";
    h.algorithm = "multi_cue";
    h.cMo = cMo;
    h.u = u;
    h.v = v;
    h.confidence = 0.9;
    out.ranked.push_back(h);
    return out;
  }
};

SupervisorOptions options() {
  SupervisorOptions o;
  o.search_area = {-0.25, 0.25, -0.25, 0.25};
  o.cells = 3;
  o.optimal_view = {30 * kDegree, 60 * kDegree, 10 * kDegree, 0.35};
  return o;
}

struct Run {
  std::vector<SupervisorStatus> statuses;
  RobotState robot;
};

Run run(World& world, Supervisor& supervisor, int iterations) {
  Run r;
  r.robot.wMt = Pose::from_array({-0.2, 0.2, 0.5, M_PI, 0, 0});
  for (int i = 0; i < iterations; ++i) {
    const CameraModel camera = world.camera(r.robot);
    const SupervisorDecision d = supervisor.step(r.robot, world.see(camera), camera);
    r.statuses.push_back(d.status);
    if (d.command.kind == RobotCommand::Kind::MoveAbsolute) r.robot.wMt = d.command.target;
    if (d.status.converged) break;
  }
  return r;
}

// The states a run went through, each once, in order.
std::vector<SupervisorState> state_order(const Run& r) {
  std::vector<SupervisorState> order;
  for (const auto& s : r.statuses)
    if (order.empty() || order.back() != s.state) order.push_back(s.state);
  return order;
}

// Drives the supervisor from the standard start until its survey returns
// onto state 4 (false if it does not within 60 iterations). `in_survey` may
// change what the estimator reports while the supervisor surveys; `states`
// gets each iteration's state.
template <class InSurvey>
bool until_survey_returns(World& world, Supervisor& supervisor, RobotState& robot, InSurvey in_survey,
                          std::vector<SupervisorState>* states = nullptr) {
  robot.wMt = Pose::from_array({-0.2, 0.2, 0.5, M_PI, 0, 0});
  for (int i = 0; i < 60; ++i) {
    const CameraModel camera = world.camera(robot);
    ObjectHypotheses seen = world.see(camera);
    const bool surveying = supervisor.state() == SupervisorState::Survey;
    if (surveying) in_survey(seen, camera);
    const SupervisorDecision d = supervisor.step(robot, seen, camera);
    if (states) states->push_back(d.status.state);
    if (d.command.kind == RobotCommand::Kind::MoveAbsolute) robot.wMt = d.command.target;
    if (surveying && supervisor.state() == SupervisorState::TangentPlane) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("with exact estimates the supervisor passes states 1 to 4 and stops at the optimal view") {
  World world;
  SupervisorOptions o = options();
  o.true_wMo = world.wMo;
  Supervisor supervisor(o);
  const Run r = run(world, supervisor, 60);
  REQUIRE(r.statuses.back().converged);
  // States come in order. With exact estimates state 3 ends centred at the
  // optimal view, so state 4 finds nothing to move and is done at once.
  CHECK(state_order(r) == std::vector<SupervisorState>{SupervisorState::Search, SupervisorState::Center,
                                              SupervisorState::HalfSphere, SupervisorState::Done});
  const Pose goal = supervisor.optimal_camera_pose(world.wMo, 0.35);
  const Pose wMc = r.robot.wMt * world.tMc;
  CHECK(translation_distance(wMc, goal) < 1e-6);
  CHECK(rotation_distance(wMc, goal) < 1e-6);
  CHECK(r.statuses.back().truth_angular_error < 1e-6);
  CHECK(r.statuses.back().truth_roll_error < 1e-6);
  CHECK(r.statuses.back().truth_position_error < 1e-6);
  // The camera at the goal sees the object's reference point at the centre.
  CHECK(r.statuses.back().image_error < 1e-3);
}

TEST_CASE("the seed's protocol: 7 moves in each of states 2, 3 and 4 after the object is found") {
  World world;
  SupervisorOptions o = options();
  o.iterations_per_state = 7;
  Supervisor supervisor(o);
  const Run r = run(world, supervisor, 100);
  REQUIRE(r.statuses.back().converged);
  std::map<SupervisorState, int> count;
  for (const auto& s : r.statuses) ++count[s.state];
  CHECK(count[SupervisorState::Center] == 7);
  CHECK(count[SupervisorState::HalfSphere] == 7);
  CHECK(count[SupervisorState::TangentPlane] == 7);
  const Pose goal = supervisor.optimal_camera_pose(world.wMo, 0.35);
  CHECK(rotation_distance(r.robot.wMt * world.tMc, goal) < 1e-6);
  // State 3's steps are equal parts of the way on the sphere.
  std::vector<double> view_errors;
  for (const auto& s : r.statuses)
    if (s.state == SupervisorState::HalfSphere) view_errors.push_back(s.view_error);
  REQUIRE(view_errors.size() == 7);
  for (std::size_t i = 1; i < view_errors.size(); ++i)
    CHECK(view_errors[i] == Approx(view_errors[0] * double(7 - i) / 7.0).margin(1e-6));
}

TEST_CASE("the same options and estimates give the same trajectory, bit for bit") {
  World a, b;
  a.noise_deg = b.noise_deg = 0.5;
  Supervisor first(options()), second(options());
  const Run ra = run(a, first, 60), rb = run(b, second, 60);
  REQUIRE(ra.statuses.size() == rb.statuses.size());
  for (std::size_t i = 0; i < ra.statuses.size(); ++i) {
    CHECK(ra.statuses[i].wMt.translation == rb.statuses[i].wMt.translation);
    CHECK(ra.statuses[i].wMt.rotation == rb.statuses[i].wMt.rotation);
  }
}

TEST_CASE("an object lost in state 3 sends the supervisor back to the search") {
  World world;
  Supervisor supervisor(options());
  RobotState robot;
  robot.wMt = Pose::from_array({0.08, -0.05, 0.45, M_PI, 0, 0});
  SupervisorState state = SupervisorState::Search;
  for (int i = 0; i < 40 && state != SupervisorState::HalfSphere; ++i) {
    const CameraModel camera = world.camera(robot);
    const auto d = supervisor.step(robot, world.see(camera), camera);
    if (d.command.kind == RobotCommand::Kind::MoveAbsolute) robot.wMt = d.command.target;
    state = d.status.state;
  }
  REQUIRE(state == SupervisorState::HalfSphere);
  const CameraModel camera = world.camera(robot);
  const auto d = supervisor.step(robot, ObjectHypotheses{}, camera);
  CHECK(d.status.state == SupervisorState::Search);
  CHECK(supervisor.state() == SupervisorState::Search);
}

TEST_CASE("bad supervisor options and a camera without a pose are clear errors") {
  SupervisorOptions o = options();
  o.optimal_view.theta = 2.0;
  CHECK_THROWS_WITH(Supervisor(o), Catch::Contains("optimal_view") && Catch::Contains("upper half-sphere"));
  Supervisor supervisor(options());
  CHECK_THROWS_WITH(supervisor.step(RobotState{}, ObjectHypotheses{}, CameraModel::from_fov(320, 240, 1.0)),
                    Catch::Contains("no pose wMc"));
}

TEST_CASE("a start turned far from looking down reaches the plane in turns within max_rotation_step") {
  World world;
  Supervisor supervisor(options());
  RobotState robot;
  // Looking down, but turned 170 deg about the vertical.
  robot.wMt = Pose::from_isometry(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.1, 0.5) *
                                                    Eigen::AngleAxisd(170 * kDegree, Eigen::Vector3d::UnitZ()) *
                                                    Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())));
  int moves = 0;
  for (; moves < 20; ++moves) {
    const CameraModel camera = world.camera(robot);
    const auto d = supervisor.step(robot, ObjectHypotheses{}, camera);
    REQUIRE(d.command.kind == RobotCommand::Kind::MoveAbsolute);
    CHECK(rotation_distance(d.command.target, robot.wMt) <= 30 * kDegree + 1e-9);
    const bool was_plane_move = d.command.target.translation.z() == Approx(0.45) &&
                                std::abs(d.command.target.translation.x() - robot.wMt.translation.x()) < 1e-12;
    robot.wMt = d.command.target;
    if (!was_plane_move) break;  // a search move: the plane was reached
  }
  CHECK(moves >= 5);  // 170 deg in steps of at most 30
  CHECK(moves <= 7);
}

TEST_CASE("the survey looks at the object from a ring around the optimal view, then returns onto it") {
  World world;
  SupervisorOptions o = options();
  o.true_wMo = world.wMo;
  o.survey_views = 4;
  o.survey_angle = 12 * kDegree;
  Supervisor supervisor(o);
  const Run r = run(world, supervisor, 60);
  REQUIRE(r.statuses.back().converged);
  CHECK(state_order(r) == std::vector<SupervisorState>{SupervisorState::Search, SupervisorState::Center,
                                              SupervisorState::HalfSphere, SupervisorState::Survey,
                                              SupervisorState::Done});
  // The survey's images: the first at the optimal view, then the four ring
  // views, each 12 deg from it as seen from the object, 90 deg apart around
  // it, and looking at the object's reference point; then the optimal view
  // again, whose estimate sets the return.
  const Pose goal = supervisor.optimal_camera_pose(world.wMo, 0.35);
  const Eigen::Vector3d centre = (world.wMo.inverse() * goal).translation.normalized();
  std::vector<Eigen::Vector3d> ring;
  int at_centre = 0;
  for (const auto& s : r.statuses) {
    if (s.state != SupervisorState::Survey) continue;
    const Eigen::Vector3d direction = (world.wMo.inverse() * s.wMc).translation.normalized();
    if (std::acos(std::clamp(direction.dot(centre), -1.0, 1.0)) < 1e-6) {
      CHECK(rotation_distance(s.wMc, goal) < 1e-6);
      if (ring.empty()) ring.push_back(direction);  // the optimal view, where the survey starts
      ++at_centre;
      continue;
    }
    CHECK(std::acos(std::clamp(direction.dot(centre), -1.0, 1.0)) == Approx(12 * kDegree).margin(1e-6));
    CHECK(s.image_error < 1e-3);
    CHECK(s.truth_position_error == Approx(2 * 0.35 * std::sin(6 * kDegree)).margin(1e-6));
    ring.push_back(direction);
  }
  REQUIRE(ring.size() == 5);
  CHECK(at_centre == 2);
  CHECK(r.statuses.back().state == SupervisorState::Done);
  CHECK(r.statuses[r.statuses.size() - 2].state == SupervisorState::Survey);  // the centre again
  for (std::size_t k = 2; k < ring.size(); ++k) {
    const Eigen::Vector3d a = (ring[k - 1] - centre).normalized(), b = (ring[k] - centre).normalized();
    CHECK(std::acos(std::clamp(a.dot(b), -1.0, 1.0)) == Approx(90 * kDegree).margin(1.0 * kDegree));
  }
  // Back on the optimal view at the end.
  const Pose wMc = r.robot.wMt * world.tMc;
  CHECK(rotation_distance(wMc, goal) < 1e-6);
  CHECK(translation_distance(wMc, goal) < 1e-6);

  SupervisorOptions bad = options();
  bad.survey_views = -1;
  CHECK_THROWS_WITH(Supervisor(bad), Catch::Contains("survey_views"));
  bad = options();
  bad.survey_views = 4;
  bad.survey_angle = 60 * kDegree;
  CHECK_THROWS_WITH(Supervisor(bad), Catch::Contains("survey_angle"));
}

namespace {
// A supervisor with a survey of four views 12 deg around the optimal view.
struct SurveyOfFour {
  static SupervisorOptions survey_options() {
    SupervisorOptions o = options();
    o.survey_views = 4;
    o.survey_angle = 12 * kDegree;
    return o;
  }
  World world;
  Supervisor supervisor{survey_options()};
  RobotState robot;
  const Pose goal = supervisor.optimal_camera_pose(world.wMo, 0.35);
};
}  // namespace

TEST_CASE_METHOD(SurveyOfFour, "an estimate lost during the survey does not steer its return: the survey's centre does") {
  // On the ring, the estimator confuses the object with one turned by 180 deg.
  const bool returned = until_survey_returns(world, supervisor, robot, [](ObjectHypotheses& seen, const CameraModel&) {
    if (seen.ranked.empty()) return;
    Eigen::Isometry3d flipped = seen.ranked[0].cMo.to_isometry();
    flipped.linear() = flipped.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    seen.ranked[0].cMo = Pose::from_isometry(flipped);
  });
  REQUIRE(returned);
  const Pose wMc = robot.wMt * world.tMc;
  CHECK(rotation_distance(wMc, goal) < 1e-6);
  CHECK(translation_distance(wMc, goal) < 1e-6);
}

TEST_CASE_METHOD(SurveyOfFour, "ring views that find nothing do not end the survey: it goes round and returns to its centre") {
  int blind_ring_views = 0;
  std::vector<SupervisorState> states;
  // Every ring view after the survey's first image finds nothing.
  const bool returned = until_survey_returns(
      world, supervisor, robot,
      [&](ObjectHypotheses& seen, const CameraModel& camera) {
        if (rotation_distance(*camera.wMc, goal) < 1e-9) return;
        seen.ranked.clear();
        ++blind_ring_views;
      },
      &states);
  REQUIRE(returned);
  CHECK(blind_ring_views == 4);
  CHECK(std::find(states.begin(), states.end(), SupervisorState::Search) - states.begin() <
        std::find(states.begin(), states.end(), SupervisorState::Survey) - states.begin());
  CHECK(std::count(states.begin() + (std::find(states.begin(), states.end(), SupervisorState::Survey) - states.begin()),
                   states.end(), SupervisorState::Search) == 0);
  const Pose wMc = robot.wMt * world.tMc;
  CHECK(rotation_distance(wMc, goal) < 1e-6);
  CHECK(translation_distance(wMc, goal) < 1e-6);
}
