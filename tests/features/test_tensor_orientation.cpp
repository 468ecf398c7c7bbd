#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "visatec/features/orientation_tensor.hpp"

using namespace visatec::features;

TEST_CASE("orientation tensor of a linear ramp is the outer product of its gradient") {
  const double gx = 0.013, gy = -0.021;
  cv::Mat ramp(30, 34, CV_32F);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = float(0.5 + gx * x + gy * y);
  for (double integration_sigma : {0.0, 1.0, 2.5}) {
    const cv::Mat t = orientation_tensor(ramp, {1.0, integration_sigma});
    REQUIRE(t.type() == CV_32FC3);
    REQUIRE(t.size() == ramp.size());
    const cv::Vec3f abc = t.at<cv::Vec3f>(15, 17);
    CHECK(abc[0] == Approx(gx * gx).epsilon(1e-3));
    CHECK(abc[1] == Approx(gx * gy).epsilon(1e-3));
    CHECK(abc[2] == Approx(gy * gy).epsilon(1e-3));
  }
}

TEST_CASE("orientation tensor scales 8-bit images to [0, 1] and rejects bad input") {
  cv::Mat eight(20, 20, CV_8U);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) eight.at<uchar>(y, x) = uchar(10 * x);
  const cv::Vec3f abc = orientation_tensor(eight).at<cv::Vec3f>(10, 10);
  CHECK(abc[0] == Approx((10.0 / 255) * (10.0 / 255)).epsilon(1e-3));
  CHECK(abc[2] == Approx(0.0).margin(1e-9));
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{eight, eight, eight}, colour);
  CHECK(orientation_tensor(colour).at<cv::Vec3f>(10, 10)[0] == Approx(abc[0]).epsilon(1e-2));
  CHECK_THROWS_WITH(orientation_tensor(cv::Mat()), Catch::Contains("empty"));
  CHECK_THROWS_WITH(orientation_tensor(eight, {0.0, 1.0}), Catch::Contains("sigma"));
  CHECK_THROWS_WITH(orientation_tensor(cv::Mat(4, 4, CV_8UC2)), Catch::Contains("2-channel"));
}
