#include "visatec/features/response_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace visatec::features {

std::vector<ResponsePeak> find_response_peaks(const cv::Mat& response, double min_value, int radius,
                                              int border, int max_count) {
  if (response.type() != CV_64FC1) throw std::invalid_argument("find_response_peaks: response must be CV_64FC1");
  radius = std::max(radius, 1);
  border = std::max(border, 0);
  cv::Mat dilated;
  cv::dilate(response, dilated, cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1}),
             {-1, -1}, 1, cv::BORDER_REPLICATE);
  std::vector<ResponsePeak> candidates;
  for (int y = border; y < response.rows - border; ++y) {
    const double* r = response.ptr<double>(y);
    const double* d = dilated.ptr<double>(y);
    for (int x = border; x < response.cols - border; ++x)
      if (r[x] > min_value && r[x] >= d[x]) candidates.push_back({{x, y}, r[x]});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const ResponsePeak& a, const ResponsePeak& b) { return a.value > b.value; });
  // Greedy suppression: equal maxima on a plateau would otherwise all survive.
  cv::Mat taken(response.size(), CV_8U, cv::Scalar(0));
  std::vector<ResponsePeak> peaks;
  for (const auto& c : candidates) {
    if (taken.at<unsigned char>(c.pixel)) continue;
    peaks.push_back(c);
    if (max_count > 0 && static_cast<int>(peaks.size()) >= max_count) break;
    const cv::Rect box(c.pixel.x - radius, c.pixel.y - radius, 2 * radius + 1, 2 * radius + 1);
    taken(box & cv::Rect(0, 0, response.cols, response.rows)).setTo(1);
  }
  return peaks;
}

cv::Point2d refine_peak_quadratic(const cv::Mat& r, cv::Point p) {
  if (p.x < 1 || p.y < 1 || p.x > r.cols - 2 || p.y > r.rows - 2) return {double(p.x), double(p.y)};
  auto at = [&](int dx, int dy) { return r.at<double>(p.y + dy, p.x + dx); };
  const double gx = 0.5 * (at(1, 0) - at(-1, 0));
  const double gy = 0.5 * (at(0, 1) - at(0, -1));
  const double hxx = at(1, 0) - 2.0 * at(0, 0) + at(-1, 0);
  const double hyy = at(0, 1) - 2.0 * at(0, 0) + at(0, -1);
  const double hxy = 0.25 * (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1));
  const double det = hxx * hyy - hxy * hxy;
  // A maximum needs a negative definite Hessian.
  if (!(det > 0.0) || !(hxx < 0.0)) return {double(p.x), double(p.y)};
  const double dx = -(hyy * gx - hxy * gy) / det;
  const double dy = -(-hxy * gx + hxx * gy) / det;
  if (std::abs(dx) > 1.0 || std::abs(dy) > 1.0) return {double(p.x), double(p.y)};
  return {p.x + dx, p.y + dy};
}

namespace {
// Vertex of the parabola through (-1, a), (0, b), (1, c).
double parabola_vertex(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -1.0, 1.0);
}
}  // namespace

cv::Point2d refine_peak_gaussian(const cv::Mat& r, cv::Point p) {
  if (p.x < 1 || p.y < 1 || p.x > r.cols - 2 || p.y > r.rows - 2) return {double(p.x), double(p.y)};
  auto log_at = [&](int dx, int dy) {
    // The floor keeps log() finite; a zero neighbour just pulls the fit to a parabola edge.
    return std::log(std::max(r.at<double>(p.y + dy, p.x + dx), 1e-300));
  };
  const double dx = parabola_vertex(log_at(-1, 0), log_at(0, 0), log_at(1, 0));
  const double dy = parabola_vertex(log_at(0, -1), log_at(0, 0), log_at(0, 1));
  return {p.x + dx, p.y + dy};
}

}  // namespace visatec::features
