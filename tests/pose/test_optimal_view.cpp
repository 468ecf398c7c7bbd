#include <catch2/catch.hpp>

#include <cmath>

#include "support/scratch_files.hpp"
#include "visatec/knowledge/knowledge_base.hpp"
#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/pose/optimal_view.hpp"
#include "visatec/pose/pose_estimators.hpp"
#include "visatec/knowledge/training.hpp"

using namespace visatec;
using namespace visatec::pose;
namespace fs = std::filesystem;

TEST_CASE("the optimal view is the lowest mean error per estimator, overall the best estimator's") {
  const std::vector<ViewTrial> trials = {
      // estimator a: view 1 best by error (two trials, mean 0.02), view 2 most confident.
      {"a", 0, 0.5, 0.10}, {"a", 1, 0.6, 0.01}, {"a", 1, 0.6, 0.03}, {"a", 2, 0.9, 0.05},
      // estimator b: view 2 best by error (0.015 < a's 0.02), view 0 most confident.
      {"b", 0, 0.95, 0.20}, {"b", 1, 0.3, 0.04}, {"b", 2, 0.4, 0.015},
  };
  const OptimalViews by_error = choose_optimal_views(trials);
  REQUIRE(by_error.per_estimator.size() == 2);
  CHECK(by_error.per_estimator.at("a").view == 1);
  CHECK(by_error.per_estimator.at("a").error == Approx(0.02));
  CHECK(by_error.per_estimator.at("a").confidence == Approx(0.6));
  CHECK(by_error.per_estimator.at("b").view == 2);
  CHECK(by_error.overall.estimator == "b");
  CHECK(by_error.overall.view == 2);

  const OptimalViews by_confidence = choose_optimal_views(trials, OptimalViewCriterion::confidence);
  CHECK(by_confidence.per_estimator.at("a").view == 2);
  CHECK(by_confidence.per_estimator.at("b").view == 0);
  CHECK(by_confidence.overall.estimator == "b");
  CHECK(by_confidence.overall.view == 0);

  // Ties keep the lower view; no trials is an error.
  const OptimalViews tie = choose_optimal_views({{"c", 3, 0.5, 0.1}, {"c", 1, 0.5, 0.1}});
  CHECK(tie.overall.view == 1);
  CHECK_THROWS_AS(choose_optimal_views({}), std::invalid_argument);
}

TEST_CASE("the optimal view is recorded in knowledge.yaml; a view the base lacks is refused") {
  const fs::path dir = test::scratch_folder("pose/optimal_view");
  const fs::path base = dir / "power_socket";
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", base,
           fs::copy_options::recursive);
  CHECK(!knowledge::read_knowledge_base(base).optimal_view);
  record_optimal_view(base, 2);
  CHECK(knowledge::read_knowledge_base(base).optimal_view == std::optional<std::size_t>(2));
  CHECK(test::read_file(base / "knowledge.yaml").find("optimal_view: 2") != std::string::npos);
  CHECK_THROWS_WITH(record_optimal_view(base, 4), Catch::Contains("has no view 4"));
  CHECK(knowledge::read_knowledge_base(base).optimal_view == std::optional<std::size_t>(2));
  CHECK_THROWS_AS(record_optimal_view(dir / "missing", 0), knowledge::KnowledgeError);
}

TEST_CASE("find_optimal_view renders a test view beside every training view and records the best") {
  const fs::path dir = test::scratch_folder("pose/find_optimal_view");
  const fs::path base = dir / "power_socket";
  fs::copy(fs::path(VISATEC_SOURCE_DIR) / "tests/graphs/valid/data/knowledge/power_socket", base,
           fs::copy_options::recursive);
  {  // the copy's scene, relative to the base, must lead to the checkout's again
    knowledge::KnowledgeBase copied = knowledge::read_knowledge_base(base);
    copied.render.scene = fs::path(VISATEC_SOURCE_DIR) / "sim/scenes/workplace.pov";
    knowledge::write_knowledge_files(base, copied);
  }
  std::size_t renders = 0;
  OptimalViewSearch search;
  search.progress = [&renders](std::size_t done, std::size_t) { renders = done; };
  const OptimalViews chosen = find_optimal_view(base, pose_estimators(), search);
  const knowledge::KnowledgeBase after = knowledge::read_knowledge_base(base);
  CHECK(renders == after.views.size());
  REQUIRE(after.optimal_view);
  CHECK(*after.optimal_view == chosen.overall.view);
  CHECK(chosen.per_estimator.count("two_d") == 0);  // in-plane only: no candidate
  CHECK(chosen.per_estimator.count("ncc_nearest_view") == 1);
  // The choice has the lowest mean error of its estimator.
  CHECK(chosen.overall.error <= chosen.per_estimator.at(chosen.overall.estimator).error);
  // The in-plane estimator was trained again, on the optimal view.
  CHECK(knowledge::load_estimator(base, "two_d", pose_estimators())->trained_views() == 1);
  CHECK_THROWS_WITH(knowledge::retrain_estimators(base, {"magic"}, pose_estimators()),
                    Catch::Contains("no database of estimator 'magic'"));
  CHECK_THROWS_AS(find_optimal_view(dir / "missing", pose_estimators()), knowledge::KnowledgeError);
}
