#pragma once
// Synthetic images with known geometry for the point feature tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace visatec::features::test_images {

// Length of [i - 0.5, i + 0.5] inside [a, b]: the exact pixel coverage of an
// interval (pixel centres at integers).
inline double coverage(int i, double a, double b) {
  return std::max(0.0, std::min(i + 0.5, b) - std::max(i - 0.5, a));
}

// A bright axis-aligned rectangle [x0, x1] x [y0, y1] on a dark background,
// exactly area-sampled (anti-aliased), CV_64F in [0, 1].
inline cv::Mat rendered_rectangle(cv::Size size, double x0, double y0, double x1, double y1,
                                  double background = 0.1, double foreground = 0.9) {
  cv::Mat image(size, CV_64F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      image.at<double>(y, x) = background + (foreground - background) * coverage(x, x0, x1) * coverage(y, y0, y1);
  return image;
}

// Mean of sign(t - c) over pixel i.
inline double mean_sign(int i, double c) {
  return std::clamp(i + 0.5 - c, 0.0, 1.0) - std::clamp(c - (i - 0.5), 0.0, 1.0);
}

// A checkerboard X-junction at the sub-pixel point (cx, cy), exactly
// area-sampled: 0.5 + 0.5 sign(x - cx) sign(y - cy) averaged over each pixel.
inline cv::Mat rendered_x_junction(cv::Size size, double cx, double cy) {
  cv::Mat image(size, CV_64F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) image.at<double>(y, x) = 0.5 + 0.5 * mean_sign(x, cx) * mean_sign(y, cy);
  return image;
}

struct Blob {
  double x, y, sigma, amplitude;
};

// A smooth, asymmetric pattern: a sum of Gaussian blobs (no aliasing, so
// rotations by warpAffine are accurate).
inline cv::Mat blob_image(cv::Size size, const std::vector<Blob>& blobs, double offset = 0.2) {
  cv::Mat image(size, CV_64F, cv::Scalar(offset));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (const auto& b : blobs)
        image.at<double>(y, x) +=
            b.amplitude * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.sigma * b.sigma));
  return image;
}

// The default asymmetric blob pattern around the centre of a size x size image.
inline cv::Mat asymmetric_blobs(int size) {
  const double c = (size - 1) / 2.0;
  return blob_image({size, size}, {{c + 5, c - 2, 3.0, 0.5},
                                   {c - 4, c + 6, 4.0, 0.35},
                                   {c - 7, c - 6, 2.5, -0.3},
                                   {c + 2, c + 9, 3.5, 0.25},
                                   {c, c, 6.0, 0.2}});
}

// `image` rotated by `angle` (radians, from +x toward +y) about `centre`, cubic.
inline cv::Mat rotated(const cv::Mat& image, cv::Point2d centre, double angle, double scale = 1.0) {
  // getRotationMatrix2D turns by +angle degrees counter-clockwise on screen
  // (from +x toward -y); negate for the +x-toward-+y convention.
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(float(centre.x), float(centre.y)), -angle * 180.0 / CV_PI, scale);
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace visatec::features::test_images
