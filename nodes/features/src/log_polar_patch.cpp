#include "visatec/features/log_polar_patch.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <fftw3.h>
#include <opencv2/imgproc.hpp>

#include "visatec/features/gaussian_derivative_kernels.hpp"
#include "visatec/features/point_feature_input.hpp"

namespace visatec::features {

namespace {
// FFTW's planner keeps process-wide state (wisdom, twiddle tables): creating or
// destroying plans from two threads at once is undefined. Executing a plan is
// thread safe, so only planning is serialised.
std::mutex& fftw_planner_mutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

double LogPolarGrid::radius(int row) const {
  if (radial_samples < 2) return min_radius;
  return min_radius * std::pow(max_radius / min_radius, double(row) / double(radial_samples - 1));
}

double LogPolarGrid::log_radius_step() const {
  return radial_samples < 2 ? 0.0 : std::log(max_radius / min_radius) / double(radial_samples - 1);
}

struct LogPolarSampler::Plans {
  fftw_plan forward = nullptr;
  fftw_plan inverse = nullptr;
};

LogPolarSampler::LogPolarSampler(LogPolarGrid grid) : grid_(grid), plans_(std::make_unique<Plans>()) {
  if (grid_.radial_samples < 2 || grid_.angular_samples < 4)
    throw std::invalid_argument("LogPolarSampler: need at least 2 radial and 4 angular samples");
  if (!(grid_.min_radius > 0.0) || !(grid_.max_radius > grid_.min_radius))
    throw std::invalid_argument("LogPolarSampler: need 0 < min_radius < max_radius");
  unit_x_.create(grid_.radial_samples, grid_.angular_samples, CV_32F);
  unit_y_.create(grid_.radial_samples, grid_.angular_samples, CV_32F);
  for (int i = 0; i < grid_.radial_samples; ++i)
    for (int j = 0; j < grid_.angular_samples; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / grid_.angular_samples;
      unit_x_.at<float>(i, j) = static_cast<float>(grid_.radius(i) * std::cos(theta));
      unit_y_.at<float>(i, j) = static_cast<float>(grid_.radius(i) * std::sin(theta));
    }
  const int rows = grid_.radial_samples, cols = grid_.angular_samples;
  std::lock_guard lock(fftw_planner_mutex());
  auto* in = fftw_alloc_complex(std::size_t(rows) * cols);
  auto* out = fftw_alloc_complex(std::size_t(rows) * cols);
  // FFTW_UNALIGNED: the plans then run on any cv::Mat buffer.
  plans_->forward = fftw_plan_dft_2d(rows, cols, in, out, FFTW_FORWARD, FFTW_ESTIMATE | FFTW_UNALIGNED);
  plans_->inverse = fftw_plan_dft_2d(rows, cols, in, out, FFTW_BACKWARD, FFTW_ESTIMATE | FFTW_UNALIGNED);
  fftw_free(in);
  fftw_free(out);
  if (!plans_->forward || !plans_->inverse) throw std::runtime_error("LogPolarSampler: FFTW could not plan");
}

LogPolarSampler::~LogPolarSampler() {
  std::lock_guard lock(fftw_planner_mutex());
  if (plans_->forward) fftw_destroy_plan(plans_->forward);
  if (plans_->inverse) fftw_destroy_plan(plans_->inverse);
}

cv::Mat LogPolarSampler::source_image(const cv::Mat& image, LogPolarSource source, double edge_sigma) {
  cv::Mat grey = to_grey_double(image, "log-polar patch");
  if (source == LogPolarSource::Grey) return grey;
  if (!(edge_sigma > 0.0)) throw std::invalid_argument("log-polar patch: edge_sigma must be positive");
  const cv::Mat g0 = gaussian_derivative_correlation_kernel(edge_sigma, 0);
  const cv::Mat g1 = gaussian_derivative_correlation_kernel(edge_sigma, 1);
  cv::Mat ix, iy, magnitude;
  cv::sepFilter2D(grey, ix, CV_64F, g1, g0, {-1, -1}, 0.0, cv::BORDER_REFLECT_101);
  cv::sepFilter2D(grey, iy, CV_64F, g0, g1, {-1, -1}, 0.0, cv::BORDER_REFLECT_101);
  cv::magnitude(ix, iy, magnitude);
  return magnitude;
}

LogPolarPatch LogPolarSampler::sample(const cv::Mat& source, const Keypoint& keypoint) const {
  if (source.type() != CV_64FC1) throw std::invalid_argument("log-polar patch: source must be CV_64FC1");
  cv::Mat map_x = unit_x_ + static_cast<float>(keypoint.position.x);
  cv::Mat map_y = unit_y_ + static_cast<float>(keypoint.position.y);
  LogPolarPatch patch;
  patch.keypoint = keypoint;
  cv::remap(source, patch.samples, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  cv::Mat complex_samples;
  cv::Mat planes[] = {patch.samples, cv::Mat::zeros(patch.samples.size(), CV_64F)};
  cv::merge(planes, 2, complex_samples);
  patch.spectrum.create(patch.samples.size(), CV_64FC2);
  fftw_execute_dft(plans_->forward, reinterpret_cast<fftw_complex*>(complex_samples.ptr<double>()),
                   reinterpret_cast<fftw_complex*>(patch.spectrum.ptr<double>()));
  cv::Mat parts[2];
  cv::split(patch.spectrum, parts);
  cv::magnitude(parts[0], parts[1], patch.magnitude);
  return patch;
}

LogPolarPatches LogPolarSampler::sample_all(const cv::Mat& image, const Keypoints& keypoints,
                                            LogPolarSource source, double edge_sigma) const {
  const cv::Mat prepared = source_image(image, source, edge_sigma);
  LogPolarPatches result;
  result.grid = grid_;
  result.source = source;
  result.patches.reserve(keypoints.size());
  for (const auto& k : keypoints) result.patches.push_back(sample(prepared, k));
  return result;
}

LogPolarRotationScale LogPolarSampler::rotation_scale(const LogPolarPatch& query,
                                                      const LogPolarPatch& prototype) const {
  const cv::Size size(grid_.angular_samples, grid_.radial_samples);
  if (query.spectrum.size() != size || prototype.spectrum.size() != size ||
      query.spectrum.type() != CV_64FC2 || prototype.spectrum.type() != CV_64FC2)
    throw std::invalid_argument("log-polar rotation_scale: patches do not come from this grid");
  // Cross-power spectrum Q conj(P) / |Q conj(P)|: its inverse transform is a
  // peak at the shift a with q(x) = p(x - a) (phase correlation).
  cv::Mat cross(size, CV_64FC2);
  for (int i = 0; i < size.height; ++i)
    for (int j = 0; j < size.width; ++j) {
      const auto q = query.spectrum.at<cv::Vec2d>(i, j);
      const auto p = prototype.spectrum.at<cv::Vec2d>(i, j);
      const double re = q[0] * p[0] + q[1] * p[1];
      const double im = q[1] * p[0] - q[0] * p[1];
      const double norm = std::hypot(re, im);
      cross.at<cv::Vec2d>(i, j) = norm > 1e-12 ? cv::Vec2d(re / norm, im / norm) : cv::Vec2d(0, 0);
    }
  cv::Mat correlation(size, CV_64FC2);
  fftw_execute_dft(plans_->inverse, reinterpret_cast<fftw_complex*>(cross.ptr<double>()),
                   reinterpret_cast<fftw_complex*>(correlation.ptr<double>()));
  cv::Mat parts[2];
  cv::split(correlation, parts);
  cv::Mat real = parts[0] / double(size.area());
  cv::Point peak;
  double peak_value = 0.0;
  cv::minMaxLoc(real, nullptr, &peak_value, nullptr, &peak);
  // Sub-sample peak by a parabola through the circular neighbours.
  auto vertex = [](double a, double b, double c) {
    const double curvature = a - 2.0 * b + c;
    return curvature < 0.0 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
  };
  const int rows = size.height, cols = size.width;
  auto at = [&](int i, int j) { return real.at<double>((i + rows) % rows, (j + cols) % cols); };
  double shift_col = peak.x + vertex(at(peak.y, peak.x - 1), peak_value, at(peak.y, peak.x + 1));
  double shift_row = peak.y + vertex(at(peak.y - 1, peak.x), peak_value, at(peak.y + 1, peak.x));
  if (shift_col > cols / 2.0) shift_col -= cols;
  if (shift_row > rows / 2.0) shift_row -= rows;
  LogPolarRotationScale result;
  result.rotation = 2.0 * std::numbers::pi * shift_col / cols;
  result.scale = std::exp(shift_row * grid_.log_radius_step());
  result.peak = peak_value;
  return result;
}

double descriptor_distance(const cv::Mat& a, const cv::Mat& b) {
  const double norm_a = cv::norm(a);
  if (!(norm_a > 0.0)) return a.size() == b.size() ? cv::norm(b) : INFINITY;
  return cv::norm(a, b) / norm_a;
}

std::string to_string(LogPolarSource source) { return source == LogPolarSource::Grey ? "grey" : "edge"; }

}  // namespace visatec::features
