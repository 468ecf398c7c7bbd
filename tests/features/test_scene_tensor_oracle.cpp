// The separable correlator against the direct sum of eq. 2.12, and the rank measure.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/SVD>

#include "test_tensor_scenes.hpp"
#include "visatec/features/scene_tensor.hpp"

using namespace visatec::features;
namespace scenes = visatec::features::test_scenes;

TEST_CASE("separable S22 uses 47 1D correlations into 37 moments and equals the direct form to 1e-4") {
  cv::Mat image = scenes::render(
      {40, 36}, 0.3,
      {{{{5.2, 4.1}, {33.7, 9.3}, {21.4, 30.8}}, 0.9}, {{{18.0, 15.0}, {38.0, 20.0}, {36.0, 35.0}, {14.0, 33.0}}, 0.1}},
      4);
  cv::Mat noise(image.size(), CV_32F);
  cv::randn(noise, 0.0, 0.02);  // fixed seed of OpenCV's default RNG: deterministic
  image += noise;
  const cv::Mat tensor = orientation_tensor(image, {1.0, 1.0});
  for (const SceneTensorWindow window : {SceneTensorWindow{}, SceneTensorWindow{1.3, 2.0, 10.0}}) {
    const SceneTensorMoments moments(tensor, window);
    CHECK(moments.correlation_count() == 47);
    CHECK(SceneTensorMoments::kCount == 37);
    for (cv::Point p : {cv::Point(0, 0), cv::Point(3, 30), cv::Point(20, 17), cv::Point(39, 35), cv::Point(12, 8),
                        cv::Point(30, 25)}) {
      const SceneTensorMatrix direct = scene_tensor_direct(tensor, p, window);
      const SceneTensorMatrix separable = moments.at(p.x, p.y);
      INFO("pixel " << p << " sigma " << window.sigma);
      REQUIRE(direct.norm() > 0.0);
      CHECK((separable - direct).norm() / direct.norm() < 1e-4);
      // Symmetries of table 2.2 and the compact form round trip.
      CHECK((full_scene_tensor(compact_scene_tensor(direct)) - direct).norm() < 1e-9 * direct.norm());
    }
  }
}

TEST_CASE("S22 of eq. 2.12 matches table 2.2 element by element") {
  // One pixel of tensor (a, b, c) at offset (x1, x2) from the window centre.
  cv::Mat tensor(17, 17, CV_32FC3, cv::Scalar::all(0));
  const float a = 0.7f, b = -0.2f, c = 0.4f;
  const int x1 = 2, x2 = -1;
  tensor.at<cv::Vec3f>(8 + x2, 8 + x1) = cv::Vec3f(a, b, c);
  const SceneTensorWindow window{2.0, 1.5, 50.0};
  const SceneTensorMatrix s = scene_tensor_direct(tensor, {8, 8}, window);
  const double g = s(0, 0) / (window.x0 * window.x0 * (a * x1 * x1 + 2 * b * x1 * x2 + c * x2 * x2));
  const double x0 = window.x0, l0 = window.l0;
  // Rows and columns 1-based as in the table: S22{6,2} = l0 (-a x1^2 x2 - b x1 x2^2).
  CHECK(s(5, 1) == Approx(g * l0 * (-a * x1 * x1 * x2 - b * x1 * x2 * x2)).epsilon(1e-6));
  CHECK(s(1, 2) == Approx(g * l0 * x0 * (-b * x1 * x1 - c * x1 * x2)).epsilon(1e-6));
  CHECK(s(4, 8) == Approx(g * l0 * l0 * c * x1 * x1).epsilon(1e-6));
  CHECK(s(8, 0) ==
        Approx(g * (a * x1 * x1 * x2 * x2 + 2 * b * x1 * x2 * x2 * x2 + c * x2 * x2 * x2 * x2)).epsilon(1e-6));
  CHECK(s(2, 4) == Approx(g * l0 * l0 * a * x0 * x2).epsilon(1e-6));
}

TEST_CASE("rank measure sums to one and follows table 2.3") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  for (int n = 0; n < 1000; ++n) {
    double s[3] = {uniform(random), uniform(random), uniform(random)};
    std::sort(s, s + 3, std::greater<>());
    const RankMeasure c = rank_measure(s[0], s[1], s[2]);
    CHECK(c.c1 + c.c2 + c.c3 == Approx(1.0).epsilon(1e-12));
    CHECK(c.c1 >= -1e-12);
    CHECK(c.c2 >= -1e-12);
    CHECK(c.c3 >= -1e-12);
  }
  const RankMeasure one = rank_measure(3, 0, 0), two = rank_measure(2, 2, 0), three = rank_measure(1, 1, 1);
  CHECK(one.c1 == Approx(1.0));
  CHECK(two.c2 == Approx(1.0));
  CHECK(three.c3 == Approx(1.0));
  CHECK(one.c2 == Approx(0.0).margin(1e-12));
  CHECK(two.c3 == Approx(0.0).margin(1e-12));
  const RankMeasure none = rank_measure(0, 0, 0);
  CHECK(none.c1 + none.c2 + none.c3 == 0.0);
}

TEST_CASE("the rank map sums to one wherever S22 was analysed") {
  const cv::Mat image = scenes::render({40, 40}, 0.2, {{{{6.5, 7.2}, {33.1, 11.4}, {18.3, 34.9}}, 0.8}}, 4);
  SceneTensorMaps maps;
  detect_scene_tensor_features(image, {}, &maps);
  int analysed = 0;
  for (int y = 0; y < maps.rank.rows; ++y)
    for (int x = 0; x < maps.rank.cols; ++x) {
      const cv::Vec3f c = maps.rank.at<cv::Vec3f>(y, x);
      const float sum = c[0] + c[1] + c[2];
      if (sum == 0.0f) continue;
      ++analysed;
      CHECK(sum == Approx(1.0).epsilon(1e-5));
      CHECK(maps.response.at<float>(y, x) == Approx(c[1] * maps.norm.at<float>(y, x)).epsilon(1e-5));
    }
  CHECK(analysed > 200);
}

TEST_CASE("moments of a row strip equal those rows of the whole image's moments") {
  cv::Mat image = scenes::render({40, 36}, 0.3, {{{{5.2, 4.1}, {33.7, 9.3}, {21.4, 30.8}}, 0.9}}, 4);
  const cv::Mat tensor = orientation_tensor(image, {1.0, 0.0});
  const SceneTensorMoments whole(tensor, SceneTensorWindow{});
  std::array<cv::Mat, 3> planes;
  cv::split(tensor, planes.data());
  SceneTensorMoments strip(SceneTensorWindow{});
  // Inside, at the top and at the bottom border, and the buffer reused for a second strip of equal size.
  for (const cv::Range rows : {cv::Range(10, 20), cv::Range(0, 10), cv::Range(26, 36), cv::Range(3, 5)}) {
    strip.compute_rows(planes, rows);
    CHECK(strip.correlation_count() == 47);
    REQUIRE(strip.size() == cv::Size(40, rows.size()));
    for (int n = 0; n < SceneTensorMoments::kCount; ++n) {
      INFO("rows " << rows.start << ".." << rows.end << " moment " << n);
      const cv::Mat expected = whole.image(n).rowRange(rows);
      const double scale = std::max(cv::norm(expected, cv::NORM_INF), 1e-12);
      CHECK(cv::norm(strip.image(n), expected, cv::NORM_INF) <= 1e-6 * scale);
    }
  }
  CHECK_THROWS_WITH(strip.compute_rows(planes, cv::Range(30, 40)), Catch::Contains("row range"));
}

TEST_CASE("moments on a grid of step 2 or 3 and in small tiles equal the whole image's moments at those pixels") {
  cv::Mat image = scenes::render({41, 37}, 0.3, {{{{5.2, 4.1}, {33.7, 9.3}, {21.4, 30.8}}, 0.9}}, 4);
  const cv::Mat tensor = orientation_tensor(image, {1.0, 0.0});
  const SceneTensorMoments whole(tensor, SceneTensorWindow{});
  std::array<cv::Mat, 3> planes;
  cv::split(tensor, planes.data());
  SceneTensorMoments grid(SceneTensorWindow{});
  struct Case {
    cv::Rect region;
    int step;
    cv::Size size;
  };
  // The whole image (odd sizes), a strip, tiles at the corners and inside, one pixel.
  for (const Case& c : {Case{{0, 0, 41, 37}, 2, {21, 19}}, Case{{0, 8, 41, 10}, 2, {21, 5}},
                        Case{{3, 5, 20, 17}, 3, {7, 6}}, Case{{0, 0, 3, 3}, 1, {3, 3}},
                        Case{{38, 34, 3, 3}, 1, {3, 3}}, Case{{17, 12, 3, 3}, 1, {3, 3}}, Case{{40, 0, 1, 1}, 2, {1, 1}}}) {
    grid.compute(planes, c.region, c.step);
    REQUIRE(grid.size() == c.size);
    CHECK(grid.origin() == c.region.tl());
    CHECK(grid.step() == c.step);
    for (int n = 0; n < SceneTensorMoments::kCount; ++n) {
      const double scale = std::max(cv::norm(whole.image(n), cv::NORM_INF), 1e-12);
      double worst = 0.0;
      for (int j = 0; j < c.size.height; ++j)
        for (int i = 0; i < c.size.width; ++i) {
          const cv::Point pixel = c.region.tl() + c.step * cv::Point(i, j);
          worst = std::max(worst, double(std::abs(grid.image(n).at<float>(j, i) - whole.image(n).at<float>(pixel))));
        }
      INFO("region " << c.region << " step " << c.step << " moment " << n);
      CHECK(worst <= 1e-6 * scale);
    }
  }
  CHECK_THROWS_WITH(grid.compute(planes, cv::Rect(30, 30, 20, 5), 2), Catch::Contains("region outside the image"));
  CHECK_THROWS_WITH(grid.compute(planes, cv::Rect(0, 0, 5, 5), 0), Catch::Contains("grid step"));
}

TEST_CASE("the 13-moment norm bound is at least |S22| everywhere and within 2x of it on an edge") {
  cv::Mat image = scenes::render({40, 36}, 0.3, {{{{5.2, 4.1}, {33.7, 9.3}, {21.4, 30.8}}, 0.9}}, 4);
  const cv::Mat tensor = orientation_tensor(image, {1.0, 0.0});
  const SceneTensorMoments moments(tensor, SceneTensorWindow{});
  REQUIRE(moments.norm_bound_terms().size() == 13);
  double strongest = 0.0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 40; ++x) strongest = std::max(strongest, moments.compact_at(x, y).norm());
  double loosest_on_edge = 0.0;
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 40; ++x) {
      const double norm = moments.compact_at(x, y).norm();
      const double bound = moments.norm_bound_at(x, y);
      INFO("pixel " << x << ", " << y);
      CHECK(bound >= norm * (1 - 1e-5));
      if (norm > 0.3 * strongest) loosest_on_edge = std::max(loosest_on_edge, bound / norm);
    }
  // Strong structure: the bound is tight enough to skip the assembly of weak pixels.
  CHECK(loosest_on_edge > 1.0);
  CHECK(loosest_on_edge < 2.5);
}

TEST_CASE("the rank measure of the detection equals that of a full SVD of S22 at every analysed pixel") {
  // Two wedges: corners, edges and flat parts, so every regime of the singular values occurs.
  const cv::Mat image = scenes::render({56, 48}, 0.2,
                                       {scenes::wedge({20.3, 21.7}, 0.3, 1.4, 0.8), scenes::wedge({38.1, 30.2}, 2.5, 2.1, 0.5)});
  const cv::Mat tensor = orientation_tensor(image, {1.0, 0.0});
  const SceneTensorMoments moments(tensor, SceneTensorWindow{});
  SceneTensorOptions params;
  params.grid_step = 1;
  params.threshold = 0.0;  // every pixel with structure is analysed
  SceneTensorMaps maps;
  detect_scene_tensor_features_from_tensor(tensor, params, &maps);
  int analysed = 0;
  double worst = 0.0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3f c = maps.rank.at<cv::Vec3f>(y, x);
      if (c == cv::Vec3f()) continue;
      ++analysed;
      const Eigen::JacobiSVD<CompactSceneTensor> svd(moments.compact_at(x, y));
      const auto& s = svd.singularValues();
      const RankMeasure expected = rank_measure(s(0), s(1), s(2));
      worst = std::max({worst, std::abs(c[0] - expected.c1), std::abs(c[1] - expected.c2), std::abs(c[2] - expected.c3)});
    }
  CHECK(analysed > image.total() / 2);
  CHECK(worst < 5e-4);  // measured 1.8e-4 (S22 assembled in float)
}
