#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "visatec/pose/hypotheses_json.hpp"

using namespace visatec;

TEST_CASE("hypotheses JSON has the documented fields and round-trips") {
  ObjectHypotheses h;
  ObjectHypothesis a;
  a.object = "power_socket";
  a.algorithm = "ncc_nearest_view";
  a.cMo = Pose::from_array({0.01, -0.02, 0.4, 0.1, 0.2, -0.3});
  a.theta = 0.2, a.phi = 1.1, a.alpha = -0.4, a.scale = 0.9, a.u = 160.5, a.v = 120.25, a.confidence = 0.8;
  h.ranked = {a, a};
  h.ranked[1].confidence = 0.5;
  const std::string text = pose::hypotheses_json(7, h);
  const auto j = nlohmann::json::parse(text);
  CHECK(j["tick"] == 7);
  REQUIRE(j["hypotheses"].size() == 2);
  for (const char* key : {"object", "algorithm", "cMo", "theta", "phi", "alpha", "scale", "u", "v", "confidence"})
    CHECK(j["hypotheses"][0].contains(key));
  CHECK(j["hypotheses"][0]["cMo"].size() == 6);
  CHECK(j["hypotheses"][0]["cMo"][2].get<double>() == 0.4);
  std::int64_t tick = -1;
  const ObjectHypotheses back = pose::hypotheses_from_json(text, "h.json", &tick);
  CHECK(tick == 7);
  REQUIRE(back.ranked.size() == 2);
  CHECK(back.ranked[0].u == 160.5);
  CHECK(back.ranked[1].confidence == 0.5);
  CHECK(translation_distance(back.ranked[0].cMo, a.cMo) < 1e-15);
  CHECK_THROWS_WITH(pose::hypotheses_from_json("{\"tick\": 1}", "bad.json"), Catch::Contains("bad.json"));
  // A tick beyond int64 written as a float (json_readers fuzz target): an error, not a cast out of range.
  std::int64_t ignored = 0;
  CHECK_THROWS_WITH(pose::hypotheses_from_json("{\"tick\": 1e300, \"hypotheses\": []}", "big.json", &ignored),
                    Catch::Contains("big.json") && Catch::Contains("tick is not a whole number"));
}

TEST_CASE("rank() orders hypotheses by confidence, best first") {
  ObjectHypotheses h;
  for (double c : {0.2, 0.9, 0.5}) {
    ObjectHypothesis x;
    x.confidence = c;
    h.ranked.push_back(x);
  }
  h.rank();
  CHECK(h.ranked[0].confidence == 0.9);
  CHECK(h.ranked[2].confidence == 0.2);
}
