#include "visatec/features/repeatability.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include <opencv2/imgproc.hpp>

namespace visatec::features {

cv::Matx33d view_change_homography(cv::Size size, const ViewChange& change, double focal) {
  if (!(change.scale > 0.0)) throw std::invalid_argument("view_change_homography: scale must be positive");
  if (std::abs(change.view_angle) >= std::numbers::pi / 2)
    throw std::invalid_argument("view_change_homography: view angle must be below 90 degrees");
  if (focal <= 0.0) focal = size.width;
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  const cv::Matx33d to_centre(1, 0, -cx, 0, 1, -cy, 0, 0, 1);
  const cv::Matx33d from_centre(1, 0, cx, 0, 1, cy, 0, 0, 1);
  const double c = std::cos(change.rotation), s = std::sin(change.rotation);
  const cv::Matx33d rotation(c, -s, 0, s, c, 0, 0, 0, 1);
  const cv::Matx33d scale(change.scale, 0, 0, 0, change.scale, 0, 0, 0, 1);
  const cv::Matx33d view(std::cos(change.view_angle), 0, 0, 0, 1, 0, std::sin(change.view_angle) / focal, 0, 1);
  return from_centre * view * scale * rotation * to_centre;
}

cv::Point2d apply_homography(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

cv::Mat warp_image(const cv::Mat& image, const cv::Matx33d& homography, cv::Size size) {
  cv::Mat out;
  cv::warpPerspective(image, out, cv::Mat(homography), size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

double RepeatabilityCount::rate() const {
  const int denominator = std::min(reference, transformed);
  return denominator > 0 ? double(repeated) / denominator : 0.0;
}

namespace {
bool inside(cv::Point2d p, cv::Size size, double border) {
  return p.x >= border && p.y >= border && p.x <= size.width - 1 - border && p.y <= size.height - 1 - border;
}
}  // namespace

RepeatabilityCount count_repeated(const Keypoints& reference, cv::Size reference_size, const Keypoints& transformed,
                                  cv::Size transformed_size, const cv::Matx33d& homography, double epsilon,
                                  double border) {
  const cv::Matx33d inverse = homography.inv();
  std::vector<cv::Point2d> mapped;  // reference points in the common region, in transformed coordinates
  for (const auto& k : reference) {
    const cv::Point2d q = apply_homography(homography, k.position);
    if (inside(k.position, reference_size, border) && inside(q, transformed_size, border)) mapped.push_back(q);
  }
  std::vector<cv::Point2d> found;
  for (const auto& k : transformed)
    if (inside(k.position, transformed_size, border) &&
        inside(apply_homography(inverse, k.position), reference_size, border))
      found.push_back(k.position);
  RepeatabilityCount count;
  count.reference = static_cast<int>(mapped.size());
  count.transformed = static_cast<int>(found.size());
  // One-to-one matching, nearest pairs first.
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i = 0; i < count.reference; ++i)
    for (int j = 0; j < count.transformed; ++j) {
      const double d = cv::norm(mapped[i] - found[j]);
      if (d <= epsilon) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> used_reference(mapped.size()), used_found(found.size());
  for (const auto& [d, i, j] : pairs) {
    if (used_reference[i] || used_found[j]) continue;
    used_reference[i] = used_found[j] = true;
    ++count.repeated;
  }
  return count;
}

std::vector<RepeatabilityRow> repeatability_sweep(const std::string& image_name, const cv::Mat& grey,
                                                  const std::string& transformation,
                                                  const std::vector<double>& parameters,
                                                  const std::vector<RepeatabilityDetector>& detectors,
                                                  const std::vector<double>& epsilons) {
  if (transformation != "scale" && transformation != "rotation" && transformation != "view")
    throw std::invalid_argument("repeatability_sweep: unknown transformation '" + transformation +
                                "' (expected scale, rotation or view)");
  std::vector<Keypoints> reference;
  for (const auto& d : detectors) reference.push_back(d.detect(grey));
  std::vector<RepeatabilityRow> rows;
  for (double parameter : parameters) {
    ViewChange change;
    const double radians = parameter * std::numbers::pi / 180.0;
    if (transformation == "scale") change.scale = parameter;
    if (transformation == "rotation") change.rotation = radians;
    if (transformation == "view") change.view_angle = radians;
    const cv::Matx33d h = view_change_homography(grey.size(), change);
    const cv::Mat warped = warp_image(grey, h, grey.size());
    for (std::size_t d = 0; d < detectors.size(); ++d) {
      const Keypoints detected = detectors[d].detect(warped);
      for (double epsilon : epsilons)
        rows.push_back({image_name, transformation, parameter, detectors[d].name, epsilon,
                        count_repeated(reference[d], grey.size(), detected, warped.size(), h, epsilon)});
    }
  }
  return rows;
}

std::vector<RepeatabilityRow> repeatability_pair(const std::string& pair_name, const cv::Mat& reference_grey,
                                                 const cv::Mat& transformed_grey, const cv::Matx33d& homography,
                                                 const std::vector<RepeatabilityDetector>& detectors,
                                                 const std::vector<double>& epsilons) {
  std::vector<RepeatabilityRow> rows;
  for (const auto& detector : detectors) {
    const Keypoints a = detector.detect(reference_grey);
    const Keypoints b = detector.detect(transformed_grey);
    for (double epsilon : epsilons)
      rows.push_back({pair_name, "pair", 0.0, detector.name, epsilon,
                      count_repeated(a, reference_grey.size(), b, transformed_grey.size(), homography, epsilon)});
  }
  return rows;
}

}  // namespace visatec::features
