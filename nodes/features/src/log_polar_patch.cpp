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

// Keys' cubic convolution weights with a = -0.5 (Catmull-Rom), third-order
// accurate. Done here rather than by cv::remap, which rounds positions to 1/32
// pixel and would break the exact rotation invariance.
void cubic_weights(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = -0.5 * t3 + t2 - 0.5 * t;
  w[1] = 1.5 * t3 - 2.5 * t2 + 1.0;
  w[2] = -1.5 * t3 + 2.0 * t2 + 0.5 * t;
  w[3] = 0.5 * t3 - 0.5 * t2;
}

double cubic_sample(const cv::Mat& image, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], wy[4];
  cubic_weights(x - fx, wx);
  cubic_weights(y - fy, wy);
  const int x0 = static_cast<int>(fx) - 1, y0 = static_cast<int>(fy) - 1;
  int columns[4];
  for (int i = 0; i < 4; ++i) columns[i] = cv::borderInterpolate(x0 + i, image.cols, cv::BORDER_REFLECT_101);
  double sum = 0.0;
  for (int j = 0; j < 4; ++j) {
    const double* row = image.ptr<double>(cv::borderInterpolate(y0 + j, image.rows, cv::BORDER_REFLECT_101));
    sum += wy[j] * (wx[0] * row[columns[0]] + wx[1] * row[columns[1]] + wx[2] * row[columns[2]] + wx[3] * row[columns[3]]);
  }
  return sum;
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
  unit_x_.create(grid_.radial_samples, grid_.angular_samples, CV_64F);
  unit_y_.create(grid_.radial_samples, grid_.angular_samples, CV_64F);
  for (int i = 0; i < grid_.radial_samples; ++i)
    for (int j = 0; j < grid_.angular_samples; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / grid_.angular_samples;
      unit_x_.at<double>(i, j) = grid_.radius(i) * std::cos(theta);
      unit_y_.at<double>(i, j) = grid_.radius(i) * std::sin(theta);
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
  LogPolarPatch patch;
  patch.keypoint = keypoint;
  patch.samples.create(unit_x_.size(), CV_64F);
  for (int i = 0; i < unit_x_.rows; ++i)
    for (int j = 0; j < unit_x_.cols; ++j)
      patch.samples.at<double>(i, j) = cubic_sample(source, keypoint.position.x + unit_x_.at<double>(i, j),
                                                    keypoint.position.y + unit_y_.at<double>(i, j));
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
  // Cross-power spectrum Q conj(P), whitened by |Q conj(P)|^(1/2): its
  // inverse transform peaks at the shift a with q(x) = p(x - a). Full
  // whitening (phase correlation) gives the sharpest peak but lets the
  // non-periodic radial axis and interpolation noise dominate; plain
  // correlation is blurred by the patches' low frequencies. The half-way
  // weighting is this implementation's "modified circular correlation" (4.3).
  // The DC term is dropped so a brightness offset does not matter.
  cv::Mat cross(size, CV_64FC2);
  double total = 0.0;
  for (int i = 0; i < size.height; ++i)
    for (int j = 0; j < size.width; ++j) {
      const auto q = query.spectrum.at<cv::Vec2d>(i, j);
      const auto p = prototype.spectrum.at<cv::Vec2d>(i, j);
      const double re = q[0] * p[0] + q[1] * p[1];
      const double im = q[1] * p[0] - q[0] * p[1];
      const double norm = std::hypot(re, im);
      const double weight = (i == 0 && j == 0) || norm < 1e-300 ? 0.0 : 1.0 / std::sqrt(norm);
      cross.at<cv::Vec2d>(i, j) = cv::Vec2d(re * weight, im * weight);
      total += norm * weight;
    }
  cv::Mat correlation(size, CV_64FC2);
  fftw_execute_dft(plans_->inverse, reinterpret_cast<fftw_complex*>(cross.ptr<double>()),
                   reinterpret_cast<fftw_complex*>(correlation.ptr<double>()));
  cv::Mat parts[2];
  cv::split(correlation, parts);
  // Normalised so that identical patches give a peak of 1.
  cv::Mat real = parts[0] / std::max(total, 1e-300);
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
