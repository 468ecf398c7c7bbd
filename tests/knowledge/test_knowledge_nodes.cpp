#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "support/scratch_files.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/testing/node_harness.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/nodes/builtin_nodes.hpp"

using namespace visatec;
namespace fs = std::filesystem;

TEST_CASE("knowledge.Train trains into a base that knowledge.Estimate reads, and pose nodes write and draw its hypotheses") {
  Registry registry;
  register_builtin_nodes(registry);
  const auto dir = test::scratch_folder("knowledge/nodes");
  testing::NodeHarness train(registry, "knowledge.Train",
                             {{"scene", std::string(VISATEC_SOURCE_DIR "/sim/scenes/workplace.pov")},
                              {"knowledge", (dir / "socket").string()},
                              {"theta_to_deg", 20.0},
                              {"theta_step_deg", 20.0},
                              {"phi_to_deg", 90.0},
                              {"phi_step_deg", 90.0},
                              {"width", std::int64_t(96)},
                              {"height", std::int64_t(72)}});
  CHECK(train.process());  // one tick, then the end of the stream
  CHECK(train.output<std::int64_t>("views") == 4);
  CHECK(train.output<std::int64_t>("rendered") == 4);
  const knowledge::KnowledgeBase base = knowledge::read_knowledge_base(dir / "socket");

  testing::NodeHarness estimate(registry, "knowledge.Estimate",
                                {{"knowledge", (dir / "socket").string()}, {"hypotheses", std::int64_t(2)}});
  const cv::Mat view = cv::imread(knowledge::view_image_file(dir / "socket", 3).string());
  estimate.set_input("image", view);
  estimate.set_input("camera", base.camera);
  estimate.process();
  const auto& hypotheses = estimate.output<ObjectHypotheses>("hypotheses");
  REQUIRE(hypotheses.ranked.size() == 2);
  CHECK(hypotheses.ranked[0].confidence > 0.95);

  testing::NodeHarness write(registry, "pose.WriteJson", {{"path", (dir / "json/h_{tick:04}.json").string()}});
  write.set_input("hypotheses", hypotheses);
  write.process();
  const std::string json = test::read_file(dir / "json/h_0000.json");
  CHECK_THAT(json, Catch::Contains("\"tick\": 0") && Catch::Contains("\"algorithm\": \"ncc_nearest_view\"") &&
                       Catch::Contains("\"cMo\"") && Catch::Contains("\"confidence\""));

  testing::NodeHarness overlay(registry, "pose.Overlay", {{"knowledge", (dir / "socket").string()}});
  const cv::Mat black(view.size(), CV_8UC3, cv::Scalar::all(0));
  overlay.set_input("image", black);
  overlay.set_input("hypotheses", hypotheses);
  overlay.process();
  const cv::Mat& drawn = overlay.output<cv::Mat>("image");
  REQUIRE(drawn.size() == view.size());
  // The best hypothesis is drawn white: the training view's edges on black.
  cv::Mat white;
  cv::inRange(drawn, cv::Scalar::all(255), cv::Scalar::all(255), white);
  CHECK(cv::countNonZero(white) > 30);
}
