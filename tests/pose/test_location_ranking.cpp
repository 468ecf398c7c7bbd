#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "visatec/pose/location_ranking.hpp"

using namespace visatec;

namespace {

ObjectHypothesis at(double u, double v, double confidence, double scale = 1.0) {
  ObjectHypothesis h;
  h.u = u, h.v = v, h.confidence = confidence, h.scale = scale;
  return h;
}

}  // namespace

TEST_CASE("ranking by location: three clusters give their best hypotheses first, then the rest") {
  // Three objects 100 px apart, radius 30 px: the strongest cluster has the
  // three best hypotheses, which plain confidence would put first.
  ObjectHypotheses h;
  h.ranked = {at(50, 50, 0.9), at(60, 45, 0.8), at(40, 58, 0.7),    // object A
              at(150, 50, 0.5), at(158, 60, 0.3),                   // object B
              at(100, 140, 0.4), at(92, 130, 0.35), at(110, 150, 0.2)};  // object C
  std::shuffle(h.ranked.begin(), h.ranked.end(), std::mt19937(3));
  pose::rank_by_location(h, 30.0);
  REQUIRE(h.ranked.size() == 8);
  const double expected[8] = {0.9, 0.5, 0.4, 0.8, 0.7, 0.35, 0.3, 0.2};
  for (std::size_t i = 0; i < 8; ++i) CHECK(h.ranked[i].confidence == expected[i]);
  CHECK(h.ranked[0].u == 50);
  CHECK(h.ranked[1].u == 150);
  CHECK(h.ranked[2].v == 140);

  SECTION("the radius scales with the first hypothesis's scale") {
    // At scale 0.2 the radius is 6 px: every hypothesis is a location of its own.
    for (ObjectHypothesis& x : h.ranked) x.scale = 0.2;
    pose::rank_by_location(h, 30.0);
    for (std::size_t i = 0; i + 1 < 8; ++i) CHECK(h.ranked[i].confidence > h.ranked[i + 1].confidence);
  }
  SECTION("radius 0 ranks by confidence alone") {
    pose::rank_by_location(h, 0.0);
    for (std::size_t i = 0; i + 1 < 8; ++i) CHECK(h.ranked[i].confidence > h.ranked[i + 1].confidence);
  }
  SECTION("a radius that is no distance is refused") {
    CHECK_THROWS_AS(pose::rank_by_location(h, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(pose::rank_by_location(h, NAN), std::invalid_argument);
  }
}

TEST_CASE("ranking by location: a permutation of the input; the firsts apart, every other near a better first") {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> position(0, 320), confidence(0, 1), scale(0.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    ObjectHypotheses h;
    const int n = 1 + trial % 20;
    for (int i = 0; i < n; ++i) {
      ObjectHypothesis x = at(position(random), position(random), confidence(random), scale(random));
      x.theta = i;  // names the input
      h.ranked.push_back(x);
    }
    if (trial % 5 == 0 && n > 1) h.ranked[1].confidence = h.ranked[0].confidence;  // a tie
    const ObjectHypotheses input = h;
    const double radius = 40;
    pose::rank_by_location(h, radius);

    REQUIRE(h.ranked.size() == input.ranked.size());
    auto key = [](const ObjectHypothesis& x) { return std::make_tuple(x.theta, x.u, x.v, x.confidence, x.scale); };
    std::vector<std::tuple<double, double, double, double, double>> a, b;
    for (const auto& x : input.ranked) a.push_back(key(x));
    for (const auto& x : h.ranked) b.push_back(key(x));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);

    // The firsts: a prefix, by confidence, none within the radius of a better first.
    auto near = [&](const ObjectHypothesis& x, const ObjectHypothesis& first) {
      return std::hypot(x.u - first.u, x.v - first.v) < radius * first.scale;
    };
    std::size_t firsts = 0;
    while (firsts < h.ranked.size() &&
           std::none_of(h.ranked.begin(), h.ranked.begin() + long(firsts),
                        [&](const ObjectHypothesis& f) { return near(h.ranked[firsts], f); }))
      ++firsts;
    CHECK(firsts >= 1);
    CHECK(h.ranked[0].confidence == std::max_element(input.ranked.begin(), input.ranked.end(), [](auto& x, auto& y) {
                                      return x.confidence < y.confidence;
                                    })->confidence);
    for (std::size_t i = 0; i + 1 < h.ranked.size(); ++i)
      if (i + 1 != firsts) CHECK(h.ranked[i].confidence >= h.ranked[i + 1].confidence);
    // Every other one lies near a first at least as confident.
    for (std::size_t i = firsts; i < h.ranked.size(); ++i)
      CHECK(std::any_of(h.ranked.begin(), h.ranked.begin() + long(firsts), [&](const ObjectHypothesis& f) {
        return near(h.ranked[i], f) && f.confidence >= h.ranked[i].confidence;
      }));
    // Ties keep their input order.
    for (std::size_t i = 0; i + 1 < h.ranked.size(); ++i)
      if (h.ranked[i].confidence == h.ranked[i + 1].confidence && (i + 1 != firsts)) CHECK(h.ranked[i].theta < h.ranked[i + 1].theta);
  }
}

TEST_CASE("the object's image radius: the median over the views of the distance holding 95 % of a view's points") {
  CHECK(pose::object_image_radius({}) == 0.0);
  CHECK(pose::object_image_radius({{}, {}}) == 0.0);
  CHECK(pose::object_image_radius({{3, 50, 10}, {70}, {20, 60}, {}}) == 60.0);
  CHECK(pose::object_image_radius({{3, 50, 10}, {70}, {20, 60}, {80, 1}}) == 65.0);
  // 40 points at 1..40 px and one far point: the 95th percentile is the 39th.
  std::vector<double> many;
  for (int i = 1; i <= 40; ++i) many.push_back(i);
  many.push_back(500);
  CHECK(pose::object_image_radius({many}) == 39.0);
}
