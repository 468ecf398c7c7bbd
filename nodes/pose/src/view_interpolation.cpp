#include "visatec/pose/view_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace visatec::pose {

namespace {

constexpr double kPi = 3.14159265358979323846;

double centre_of(const ViewPatchOptions& o) { return 0.5 * double(o.size - 1); }

// The patch of view b on the grid of view a (b turned by `twist` into a's frame).
cv::Mat turned_patch(const cv::Mat& patch, double twist) {
  const double c = 0.5 * double(patch.cols - 1);
  // Sample b at R(-twist) (d - c) + c for each grid point d of a.
  const double cs = std::cos(twist), sn = std::sin(twist);
  cv::Mat map = (cv::Mat_<double>(2, 3) << cs, sn, c - cs * c - sn * c, -sn, cs, c + sn * c - cs * c);
  cv::Mat out;
  cv::warpAffine(patch, out, map, patch.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

bool same(double a, double b) { return std::abs(a - b) < 1e-6; }

// The weighted correlation coefficient of two patches.
double weighted_correlation(const cv::Mat& weight, const cv::Mat& a, const cv::Mat& b) {
  double sw = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int i = 0; i < a.rows; ++i)
    for (int j = 0; j < a.cols; ++j) {
      const double w = weight.at<float>(i, j);
      if (w <= 0) continue;
      const double x = a.at<float>(i, j), y = b.at<float>(i, j);
      sw += w, sa += w * x, sb += w * y, saa += w * x * x, sbb += w * y * y, sab += w * x * y;
    }
  if (!(sw > 0)) return 0.0;
  const double va = saa - sa * sa / sw, vb = sbb - sb * sb / sw, cab = sab - sa * sb / sw;
  return va > 0 && vb > 0 ? cab / std::sqrt(va * vb) : 0.0;
}

}  // namespace

cv::Mat blurred_patch_source(const cv::Mat& grey, double sigma) {
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  if (sigma > 0) cv::GaussianBlur(f, f, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  return f;
}

cv::Mat blurred_around(const cv::Mat& image, cv::Point2d centre, double radius, double sigma) {
  cv::Mat out = image.clone();
  if (!(sigma > 0)) return out;
  const int margin = int(std::ceil(3 * sigma));
  const cv::Rect inner = cv::Rect(int(std::floor(centre.x - radius)), int(std::floor(centre.y - radius)),
                                  int(std::ceil(2 * radius)) + 1, int(std::ceil(2 * radius)) + 1) &
                         cv::Rect(0, 0, image.cols, image.rows);
  if (inner.empty()) return out;
  const cv::Rect outer =
      cv::Rect(inner.x - margin, inner.y - margin, inner.width + 2 * margin, inner.height + 2 * margin) &
      cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat blurred;
  cv::GaussianBlur(image(outer), blurred, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  blurred(inner - outer.tl()).copyTo(out(inner));
  return out;
}

cv::Mat sample_patch(const cv::Mat& source, cv::Point2d centre, double angle, double scale,
                     const ViewPatchOptions& options) {
  const int n = options.size;
  cv::Mat map_x(n, n, CV_32F), map_y(n, n, CV_32F);
  const double c = centre_of(options), cs = scale * std::cos(angle), sn = scale * std::sin(angle);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double dx = options.step * (j - c), dy = options.step * (i - c);
      map_x.at<float>(i, j) = float(centre.x + cs * dx - sn * dy);
      map_y.at<float>(i, j) = float(centre.y + sn * dx + cs * dy);
    }
  cv::Mat out;
  cv::remap(source, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

double view_twist(const Pose& a_cMo, const Pose& b_cMo) {
  const Eigen::Matrix3d relative = a_cMo.rotation_matrix() * b_cMo.rotation_matrix().transpose();
  const Eigen::Quaterniond q(relative);
  return std::remainder(2.0 * std::atan2(q.z(), q.w()), 2.0 * kPi);
}

std::vector<ViewAppearance> view_appearances(const std::vector<PatchView>& views, const ViewPatchOptions& options,
                                             double max_gap) {
  std::vector<ViewAppearance> out(views.size());
  const int n = options.size;
  const double c = centre_of(options);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const PatchView& view = views[k];
    ViewAppearance& a = out[k];
    a.patch = view.patch;
    if (view.patch.empty()) continue;
    // The neighbours on each side of each axis: the nearest view of the same
    // roll and distance at the same phi (theta axis) or the same theta (phi axis).
    auto derivative = [&](bool theta_axis, cv::Mat& d, cv::Mat& d2, double& step, int& below, int& above) {
      double gap_below = max_gap + 1e-9, gap_above = max_gap + 1e-9;
      for (std::size_t m = 0; m < views.size(); ++m) {
        const knowledge::ViewLabel& l = views[m].label;
        if (m == k || views[m].patch.empty() || !same(l.roll, view.label.roll) || !same(l.distance, view.label.distance))
          continue;
        if (!same(theta_axis ? l.phi : l.theta, theta_axis ? view.label.phi : view.label.theta)) continue;
        const double gap = theta_axis ? l.theta - view.label.theta : std::remainder(l.phi - view.label.phi, 2 * kPi);
        if (gap > 0 && gap < gap_above) gap_above = gap, above = int(m);
        if (gap < 0 && -gap < gap_below) gap_below = -gap, below = int(m);
      }
      auto turned = [&](int m) { return turned_patch(views[std::size_t(m)].patch, view_twist(view.cMo, views[std::size_t(m)].cMo)); };
      if (above >= 0 && below >= 0) {
        // The parabola through the three views (uneven gaps allowed).
        const cv::Mat up = turned(above) - view.patch, down = view.patch - turned(below);
        const double ha = gap_above, hb = gap_below;
        d = (hb * hb * up + ha * ha * down) / (ha * hb * (ha + hb));
        d2 = 2.0 * (up / ha - down / hb) / (ha + hb);
        step = std::max(ha, hb);
      } else if (above >= 0) {
        d = (turned(above) - view.patch) / gap_above;
        step = gap_above;
      } else if (below >= 0) {
        d = (view.patch - turned(below)) / gap_below;
        step = gap_below;
      }
    };
    int theta_below = -1, theta_above = -1, phi_below = -1, phi_above = -1;
    derivative(true, a.d_theta, a.d2_theta, a.theta_step, theta_below, theta_above);
    // At the pole a change of phi is an in-plane turn only: no phi of its own.
    if (view.label.theta > 1e-6) derivative(false, a.d_phi, a.d2_phi, a.phi_step, phi_below, phi_above);
    // The mixed derivative from the corners of the neighbourhood (the phi
    // derivative changes with theta: nothing at the pole, most at the rim).
    if (!a.d_theta.empty() && !a.d_phi.empty()) {
      auto label_of = [&](int m) { return m >= 0 ? views[std::size_t(m)].label : view.label; };
      const double theta_low = label_of(theta_below).theta, theta_high = label_of(theta_above).theta;
      const double phi_low = label_of(phi_below).phi, phi_high = label_of(phi_above).phi;
      auto corner = [&](double theta, double phi) -> int {
        for (std::size_t m = 0; m < views.size(); ++m) {
          const knowledge::ViewLabel& l = views[m].label;
          if (!views[m].patch.empty() && same(l.roll, view.label.roll) && same(l.distance, view.label.distance) &&
              same(l.theta, theta) && (theta < 1e-6 ? true : same(std::remainder(l.phi - phi, 2 * kPi), 0.0)) &&
              (theta >= 1e-6 || same(std::remainder(l.phi - phi, 2 * kPi), 0.0)))
            return int(m);
        }
        return -1;
      };
      const int corners[4] = {corner(theta_high, phi_high), corner(theta_high, phi_low), corner(theta_low, phi_high),
                              corner(theta_low, phi_low)};
      if (std::all_of(std::begin(corners), std::end(corners), [](int m) { return m >= 0; })) {
        auto turned = [&](int m) { return turned_patch(views[std::size_t(m)].patch, view_twist(view.cMo, views[std::size_t(m)].cMo)); };
        a.d_theta_phi = (turned(corners[0]) - turned(corners[1]) - turned(corners[2]) + turned(corners[3])) /
                        ((theta_high - theta_low) * std::remainder(phi_high - phi_low, 2 * kPi));
      }
    }
    double top = 0;
    cv::minMaxLoc(view.patch, nullptr, &top);
    cv::Mat object = view.patch > 0.15 * top;
    cv::dilate(object, object, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
    a.weight = cv::Mat::zeros(n, n, CV_32F);
    const double radius = c - 1.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (object.at<std::uint8_t>(i, j) && std::hypot(i - c, j - c) <= radius) a.weight.at<float>(i, j) = 1.0f;
  }
  return out;
}

ViewInterpolation interpolate_view(const cv::Mat& source, const ViewAppearance& view, PatchAlignment start,
                                   const ViewPatchOptions& options) {
  ViewInterpolation result;
  result.alignment = start;
  if (view.patch.empty() || (view.d_theta.empty() && view.d_phi.empty())) return result;
  const int n = options.size;
  const double c = centre_of(options), h = options.step;
  const bool with_theta = !view.d_theta.empty(), with_phi = !view.d_phi.empty();
  // Unknowns: a (theta), b (phi), tx, ty, rotation, log scale, gain, offset;
  // a, b, gain and offset are kept, the similarity's corrections composed. An
  // axis without derivatives has a zero column, held at 0 by a small ridge.
  using Vector8 = Eigen::Matrix<double, 8, 1>;
  using Matrix8 = Eigen::Matrix<double, 8, 8>;
  double a = 0, b = 0, gain = 0, offset = 0;
  PatchAlignment& w = result.alignment;
  auto at = [](const cv::Mat& m, int i, int j) { return m.empty() ? 0.0 : double(m.at<float>(i, j)); };
  // The model's appearance at offsets (a, b) and its derivatives along them.
  auto model = [&](int i, int j, double& value, double& along_theta, double& along_phi) {
    const double d1t = at(view.d_theta, i, j), d2t = at(view.d2_theta, i, j);
    const double d1p = at(view.d_phi, i, j), d2p = at(view.d2_phi, i, j), dtp = at(view.d_theta_phi, i, j);
    value = view.patch.at<float>(i, j) + a * d1t + 0.5 * a * a * d2t + b * d1p + 0.5 * b * b * d2p + a * b * dtp;
    along_theta = d1t + a * d2t + b * dtp;
    along_phi = d1p + b * d2p + a * dtp;
  };
  cv::Mat query;
  Vector8 row;
  std::vector<double> residuals;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    query = sample_patch(source, {w.u, w.v}, w.alpha, w.scale, options);
    Matrix8 normal = Matrix8::Zero();
    Vector8 rhs = Vector8::Zero();
    // Robust weights (Cauchy, scale from the median absolute residual): the
    // background of a cluttered scene or an occluder inside the object's
    // samples is outvoted instead of pulling the fit.
    residuals.clear();
    for (int i = 1; i + 1 < n; ++i)
      for (int j = 1; j + 1 < n; ++j)
        if (view.weight.at<float>(i, j) > 0) {
          double value, along_theta, along_phi;
          model(i, j, value, along_theta, along_phi);
          residuals.push_back(std::abs((1 + gain) * value + offset - query.at<float>(i, j)));
        }
    if (residuals.empty()) return result;
    std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
    const double spread = std::max(1.0, 2.385 * 1.4826 * residuals[residuals.size() / 2]);
    for (int i = 1; i + 1 < n; ++i)
      for (int j = 1; j + 1 < n; ++j) {
        float weight = view.weight.at<float>(i, j);
        if (weight <= 0) continue;
        // The query's gradient per view pixel of the grid.
        const double gx = (query.at<float>(i, j + 1) - query.at<float>(i, j - 1)) / (2 * h);
        const double gy = (query.at<float>(i + 1, j) - query.at<float>(i - 1, j)) / (2 * h);
        const double dx = h * (j - c), dy = h * (i - c);
        double value, along_theta, along_phi;
        model(i, j, value, along_theta, along_phi);
        row << (1 + gain) * along_theta, (1 + gain) * along_phi, -gx, -gy, dy * gx - dx * gy, -(dx * gx + dy * gy), value,
            1.0;
        const double residual = (1 + gain) * value + offset - query.at<float>(i, j);
        weight /= float(1.0 + (residual / spread) * (residual / spread));
        normal.selfadjointView<Eigen::Upper>().rankUpdate(row, weight);
        rhs.noalias() -= (weight * residual) * row;
      }
    if (!with_theta) normal(0, 0) = 1.0;
    if (!with_phi) normal(1, 1) = 1.0;
    const Vector8 step = normal.selfadjointView<Eigen::Upper>().ldlt().solve(rhs);
    if (!step.allFinite()) return result;
    const double da = with_theta ? step(0) : 0.0, db = with_phi ? step(1) : 0.0;
    const double tx = step(2), ty = step(3), rotation = step(4), log_scale = step(5);
    a += da, b += db, gain += step(6), offset += step(7);
    const double cs = w.scale * std::cos(w.alpha), sn = w.scale * std::sin(w.alpha);
    w.u += cs * tx - sn * ty;
    w.v += sn * tx + cs * ty;
    w.alpha = std::remainder(w.alpha + rotation, 2 * kPi);
    w.scale *= std::exp(log_scale);
    if (!(w.scale > 0) || !std::isfinite(w.u) || !std::isfinite(w.v) || !std::isfinite(a) || !std::isfinite(b)) return result;
    if (std::hypot(tx, ty) < 0.01 && std::abs(rotation) < 1e-4 && std::abs(log_scale) < 1e-4 && std::abs(da) < 1e-5 &&
        std::abs(db) < 1e-5)
      break;
  }
  result.d_theta = a;
  result.d_phi = b;
  query = sample_patch(source, {w.u, w.v}, w.alpha, w.scale, options);
  // Correlation of the model with the query over the weighted samples.
  cv::Mat fitted(n, n, CV_32F);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double value, along_theta, along_phi;
      model(i, j, value, along_theta, along_phi);
      fitted.at<float>(i, j) = float((1 + gain) * value + offset);
    }
  result.correlation = weighted_correlation(view.weight, fitted, query);
  const bool near = (!with_theta || std::abs(result.d_theta) <= options.max_offset * view.theta_step) &&
                    (!with_phi || std::abs(result.d_phi) <= options.max_offset * view.phi_step);
  result.accepted = near && result.correlation >= options.min_correlation && std::isfinite(result.d_theta) &&
                    std::isfinite(result.d_phi);
  return result;
}

double patch_correlation(const cv::Mat& source, const ViewAppearance& view, PatchAlignment alignment,
                         const ViewPatchOptions& options) {
  if (view.patch.empty()) return 0.0;
  const cv::Mat query = sample_patch(source, {alignment.u, alignment.v}, alignment.alpha, alignment.scale, options);
  return weighted_correlation(view.weight, view.patch, query);
}

}  // namespace visatec::pose
