#include "visatec/features/cartesian_invariants.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "visatec/features/gaussian_derivative_kernels.hpp"
#include "visatec/features/point_feature_input.hpp"

namespace visatec::features {

GaussianJet gaussian_jet(const cv::Mat& grey, cv::Point2d point, double sigma) {
  if (grey.type() != CV_64FC1 || grey.empty()) throw std::invalid_argument("gaussian_jet: need a CV_64FC1 image");
  if (!(sigma > 0.0)) throw std::invalid_argument("gaussian_jet: sigma must be positive");
  // 6 sigma: third derivatives weight the image by up to t^3 times the third
  // Gaussian derivative, whose tail beyond 4-5 sigma is not negligible.
  const int radius = gaussian_kernel_radius(sigma, 6.0);
  // The window is every pixel within `radius` of the point, so it is symmetric
  // about the point: a rotated image then sees exactly the rotated window.
  const int x_start = static_cast<int>(std::ceil(point.x - radius));
  const int y_start = static_cast<int>(std::ceil(point.y - radius));
  const int nx = static_cast<int>(std::floor(point.x + radius)) - x_start + 1;
  const int ny = static_cast<int>(std::floor(point.y + radius)) - y_start + 1;
  // kx[order][t]: g^(order)(x0 - i) for column i = x_start + t; likewise ky.
  std::vector<double> kx(4 * nx), ky(4 * ny);
  for (int order = 0; order < 4; ++order) {
    for (int t = 0; t < nx; ++t) kx[order * nx + t] = gaussian_derivative(sigma, order, point.x - (x_start + t));
    for (int t = 0; t < ny; ++t) ky[order * ny + t] = gaussian_derivative(sigma, order, point.y - (y_start + t));
  }
  // Renormalise order 0 so a constant image gives L = constant exactly.
  double sum_x = 0, sum_y = 0;
  for (int t = 0; t < nx; ++t) sum_x += kx[t];
  for (int t = 0; t < ny; ++t) sum_y += ky[t];
  for (int t = 0; t < nx; ++t) kx[t] /= sum_x;
  for (int t = 0; t < ny; ++t) ky[t] /= sum_y;
  std::vector<int> columns(nx);
  for (int t = 0; t < nx; ++t) columns[t] = cv::borderInterpolate(x_start + t, grey.cols, cv::BORDER_REFLECT_101);
  // Rows first: h[order][row] = sum_i f(row, i) kx[order][i].
  std::array<std::vector<double>, 4> h;
  for (auto& v : h) v.assign(ny, 0.0);
  for (int s = 0; s < ny; ++s) {
    const double* row = grey.ptr<double>(cv::borderInterpolate(y_start + s, grey.rows, cv::BORDER_REFLECT_101));
    for (int t = 0; t < nx; ++t) {
      const double f = row[columns[t]];
      for (int order = 0; order < 4; ++order) h[order][s] += f * kx[order * nx + t];
    }
  }
  auto d = [&](int order_x, int order_y) {
    double sum = 0.0;
    for (int s = 0; s < ny; ++s) sum += h[order_x][s] * ky[order_y * ny + s];
    return sum * std::pow(sigma, order_x + order_y);
  };
  GaussianJet jet;
  jet.l = d(0, 0);
  jet.lx = d(1, 0);
  jet.ly = d(0, 1);
  jet.lxx = d(2, 0);
  jet.lxy = d(1, 1);
  jet.lyy = d(0, 2);
  jet.lxxx = d(3, 0);
  jet.lxxy = d(2, 1);
  jet.lxyy = d(1, 2);
  jet.lyyy = d(0, 3);
  return jet;
}

CartesianInvariants cartesian_invariants(const GaussianJet& j) {
  // Index 0 = x, 1 = y; the sums below are the Einstein contractions spelled out.
  const double g[2] = {j.lx, j.ly};
  const double h[2][2] = {{j.lxx, j.lxy}, {j.lxy, j.lyy}};
  const double t[2][2][2] = {{{j.lxxx, j.lxxy}, {j.lxxy, j.lxyy}}, {{j.lxxy, j.lxyy}, {j.lxyy, j.lyyy}}};
  const double eps[2][2] = {{0.0, 1.0}, {-1.0, 0.0}};
  const double gg = g[0] * g[0] + g[1] * g[1];
  const double laplacian = h[0][0] + h[1][1];
  double hgg = 0, eps_hgg = 0, eps_tggg = 0, eps_laplacian_grad_g = 0, tggg = 0, laplacian_grad_g = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      hgg += g[a] * h[a][b] * g[b];
      // eps_ij Ljk Li Lk
      for (int k = 0; k < 2; ++k) eps_hgg += eps[a][b] * h[b][k] * g[a] * g[k];
      // eps_ij Ljkk Li (times Ll Ll below)
      for (int k = 0; k < 2; ++k) eps_laplacian_grad_g += eps[a][b] * t[b][k][k] * g[a];
      // Liij Lj
      laplacian_grad_g += t[a][a][b] * g[b];
      for (int k = 0; k < 2; ++k) {
        tggg += t[a][b][k] * g[a] * g[b] * g[k];
        for (int l = 0; l < 2; ++l) eps_tggg += eps[a][b] * t[b][k][l] * g[a] * g[k] * g[l];
      }
    }
  CartesianInvariants ir;
  ir[0] = j.l;
  ir[1] = gg;
  ir[2] = laplacian * gg - hgg;
  ir[3] = -eps_hgg;
  ir[4] = hgg;
  ir[5] = -(eps_tggg - eps_laplacian_grad_g * gg);
  ir[6] = laplacian_grad_g * gg - tggg;
  ir[7] = -eps_tggg;
  ir[8] = tggg;
  return ir;
}

cv::Mat cartesian_invariant_descriptors(const cv::Mat& image, const Keypoints& keypoints,
                                        const std::vector<double>& sigmas) {
  if (sigmas.empty()) throw std::invalid_argument("cartesian invariants: need at least one sigma");
  for (double s : sigmas)
    if (!(s > 0.0)) throw std::invalid_argument("cartesian invariants: sigmas must be positive");
  const cv::Mat grey = to_grey_double(image, "cartesian invariants");
  cv::Mat descriptors(static_cast<int>(keypoints.size()), 9 * static_cast<int>(sigmas.size()), CV_64F);
  for (int n = 0; n < descriptors.rows; ++n)
    for (std::size_t s = 0; s < sigmas.size(); ++s) {
      const auto ir = cartesian_invariants(gaussian_jet(grey, keypoints[n].position, sigmas[s]));
      for (int i = 0; i < 9; ++i) descriptors.at<double>(n, int(9 * s) + i) = ir[i];
    }
  return descriptors;
}

Keypoints with_cartesian_invariants(const Keypoints& keypoints, const cv::Mat& descriptors,
                                    const std::vector<double>& sigmas) {
  if (descriptors.rows != static_cast<int>(keypoints.size()) ||
      descriptors.cols != 9 * static_cast<int>(sigmas.size()))
    throw std::invalid_argument("with_cartesian_invariants: descriptor matrix does not match keypoints and sigmas");
  Keypoints out = keypoints;
  for (int n = 0; n < descriptors.rows; ++n)
    for (std::size_t s = 0; s < sigmas.size(); ++s)
      for (int i = 0; i < 9; ++i) {
        std::string name = "ir" + std::to_string(i + 1);
        if (sigmas.size() > 1) name += "_s" + std::to_string(s);
        out[n].attributes.emplace_back(std::move(name), descriptors.at<double>(n, int(9 * s) + i));
      }
  return out;
}

}  // namespace visatec::features
