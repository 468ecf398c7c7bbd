#include "visatec/features/structure_multivector.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "visatec/features/point_feature_input.hpp"
#include "visatec/features/response_peaks.hpp"

namespace visatec::features {

namespace {
using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

void check(const StructureMultivectorParameters& p) {
  if (!(p.fine_scale > 0.0) || !(p.coarse_scale > p.fine_scale))
    throw std::invalid_argument("structure multivector: need 0 < fine_scale < coarse_scale");
  if (p.orientation_sigma < 0.0) throw std::invalid_argument("structure multivector: orientation_sigma must be >= 0");
  if (p.energy_sigma < 0.0) throw std::invalid_argument("structure multivector: energy_sigma must be >= 0");
}

// Inverse transform of spectrum * (ha + i hb) for two real filters whose
// outputs are real: one complex inverse DFT gives both (real part a, imaginary b).
void filter_pair(const cv::Mat& spectrum, const cv::Mat& response_a, const cv::Mat& response_b, cv::Mat& a,
                 cv::Mat& b) {
  cv::Mat product(spectrum.size(), CV_64FC2);
  for (int y = 0; y < spectrum.rows; ++y) {
    const auto* s = spectrum.ptr<Complex>(y);
    const auto* ha = response_a.ptr<Complex>(y);
    const auto* hb = response_b.ptr<Complex>(y);
    auto* out = product.ptr<Complex>(y);
    for (int x = 0; x < spectrum.cols; ++x) out[x] = s[x] * (ha[x] + Complex(0, 1) * hb[x]);
  }
  cv::Mat result;
  cv::dft(product, result, cv::DFT_INVERSE | cv::DFT_SCALE);
  cv::Mat parts[2];
  cv::split(result, parts);
  a = parts[0];
  b = parts[1];
}
}  // namespace

StructureMultivectorFields structure_multivector(const cv::Mat& image, const StructureMultivectorParameters& p) {
  check(p);
  const cv::Mat grey = to_grey_double(image, "structure multivector");
  // Mirror padding: the Poisson kernels decay only as 1/r^3, so the periodic
  // DFT would otherwise mix opposite borders.
  const int margin = std::max(16, static_cast<int>(std::ceil(8.0 * p.coarse_scale)));
  const int width = cv::getOptimalDFTSize(grey.cols + 2 * margin);
  const int height = cv::getOptimalDFTSize(grey.rows + 2 * margin);
  cv::Mat padded;
  cv::copyMakeBorder(grey, padded, margin, height - grey.rows - margin, margin, width - grey.cols - margin,
                     cv::BORDER_REFLECT_101);
  cv::Mat spectrum;
  cv::dft(padded, spectrum, cv::DFT_COMPLEX_OUTPUT);

  // The seven filters' frequency responses, as complex images.
  cv::Mat h0(spectrum.size(), CV_64FC2), h1x(spectrum.size(), CV_64FC2), h1y(spectrum.size(), CV_64FC2),
      h2c(spectrum.size(), CV_64FC2), h2s(spectrum.size(), CV_64FC2), h3c(spectrum.size(), CV_64FC2),
      h3s(spectrum.size(), CV_64FC2);
  const Complex minus_i(0, -1);
  for (int y = 0; y < height; ++y) {
    const double v = (y <= height / 2 ? y : y - height) / double(height);
    for (int x = 0; x < width; ++x) {
      const double u = (x <= width / 2 ? x : x - width) / double(width);
      const double rho = std::hypot(u, v);
      const double band = std::exp(-2 * kPi * p.fine_scale * rho) - std::exp(-2 * kPi * p.coarse_scale * rho);
      const double phi = std::atan2(v, u);
      h0.at<Complex>(y, x) = band;
      h1x.at<Complex>(y, x) = minus_i * std::cos(phi) * band;
      h1y.at<Complex>(y, x) = minus_i * std::sin(phi) * band;
      h2c.at<Complex>(y, x) = std::cos(2 * phi) * band;
      h2s.at<Complex>(y, x) = std::sin(2 * phi) * band;
      h3c.at<Complex>(y, x) = minus_i * std::cos(3 * phi) * band;
      h3s.at<Complex>(y, x) = minus_i * std::sin(3 * phi) * band;
    }
  }
  // Nyquist row/column (even sizes): a real output needs a real response there;
  // the odd filters are imaginary, so zero them at those frequencies.
  for (auto* h : {&h1x, &h1y, &h3c, &h3s}) {
    if (width % 2 == 0) h->col(width / 2).setTo(cv::Scalar(0, 0));
    if (height % 2 == 0) h->row(height / 2).setTo(cv::Scalar(0, 0));
  }
  cv::Mat f0, f1x, f1y, f2c, f2s, f3c, f3s, unused;
  filter_pair(spectrum, h1x, h1y, f1x, f1y);
  filter_pair(spectrum, h2c, h2s, f2c, f2s);
  filter_pair(spectrum, h3c, h3s, f3c, f3s);
  filter_pair(spectrum, h0, cv::Mat::zeros(spectrum.size(), CV_64FC2), f0, unused);

  // e^{4i theta} up to a positive factor; smoothing it averages orientation
  // with the model's pi/2 symmetry built in.
  cv::Mat z4x(grey.size(), CV_64F), z4y(grey.size(), CV_64F);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      const int py = y + margin, px = x + margin;
      const Complex c1(f1x.at<double>(py, px), f1y.at<double>(py, px));
      const Complex c2(f2c.at<double>(py, px), f2s.at<double>(py, px));
      const Complex c3(f3c.at<double>(py, px), f3s.at<double>(py, px));
      const Complex z = c1 * c3 + c2 * c2;
      z4x.at<double>(y, x) = z.real();
      z4y.at<double>(y, x) = z.imag();
    }
  if (p.orientation_sigma > 0.0) {
    cv::GaussianBlur(z4x, z4x, {0, 0}, p.orientation_sigma, p.orientation_sigma, cv::BORDER_REFLECT_101);
    cv::GaussianBlur(z4y, z4y, {0, 0}, p.orientation_sigma, p.orientation_sigma, cv::BORDER_REFLECT_101);
  }

  StructureMultivectorFields fields;
  for (auto* m : {&fields.orientation, &fields.major_amplitude, &fields.major_phase, &fields.minor_amplitude,
                  &fields.minor_phase})
    m->create(grey.size(), CV_64F);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      const int py = y + margin, px = x + margin;
      const double e0 = f0.at<double>(py, px);
      const Complex c1(f1x.at<double>(py, px), f1y.at<double>(py, px));
      const Complex c2(f2c.at<double>(py, px), f2s.at<double>(py, px));
      const Complex c3(f3c.at<double>(py, px), f3s.at<double>(py, px));
      const double theta0 = 0.25 * std::atan2(z4y.at<double>(y, x), z4x.at<double>(y, x));
      struct Parts {
        double theta, pM, qM, pm, qm;
      };
      auto steer = [&](double theta) {
        const Complex a = std::polar(1.0, -theta) * c1;
        const Complex b = std::polar(1.0, -3 * theta) * c3;
        const Complex c = std::polar(1.0, -2 * theta) * c2;
        return Parts{theta, 0.5 * (e0 + c.real()), 0.5 * (a.real() + b.real()), 0.5 * (e0 - c.real()),
                     0.5 * (a.imag() - b.imag())};
      };
      Parts parts = steer(theta0);
      if (std::hypot(parts.pm, parts.qm) > std::hypot(parts.pM, parts.qM)) parts = steer(theta0 + 0.5 * kPi);
      double theta = std::fmod(parts.theta, kPi);
      if (theta < 0) theta += kPi;
      fields.orientation.at<double>(y, x) = theta;
      fields.major_amplitude.at<double>(y, x) = std::hypot(parts.pM, parts.qM);
      fields.major_phase.at<double>(y, x) = std::atan2(parts.qM, parts.pM);
      fields.minor_amplitude.at<double>(y, x) = std::hypot(parts.pm, parts.qm);
      fields.minor_phase.at<double>(y, x) = std::atan2(parts.qm, parts.pm);
    }
  return fields;
}

Keypoints structure_multivector_corners(const StructureMultivectorFields& fields,
                                        const StructureMultivectorParameters& p) {
  check(p);
  if (fields.minor_amplitude.empty() || fields.minor_amplitude.type() != CV_64FC1)
    throw std::invalid_argument("structure multivector corners: fields are empty or not CV_64F");
  cv::Mat energy = fields.minor_amplitude.mul(fields.minor_amplitude);
  if (p.energy_sigma > 0.0) cv::GaussianBlur(energy, energy, {0, 0}, p.energy_sigma, p.energy_sigma, cv::BORDER_REFLECT_101);
  const auto peaks = find_response_peaks(energy, p.epsilon, p.nms_radius, std::max(1, p.nms_radius), p.max_keypoints);
  Keypoints keypoints;
  keypoints.reserve(peaks.size());
  for (const auto& peak : peaks) {
    Keypoint k;
    k.position = p.subpixel ? refine_peak_gaussian(energy, peak.pixel) : cv::Point2d(peak.pixel.x, peak.pixel.y);
    k.response = peak.value;
    k.attributes = {{"orientation", fields.orientation.at<double>(peak.pixel)},
                    {"major_amplitude", fields.major_amplitude.at<double>(peak.pixel)},
                    {"major_phase", fields.major_phase.at<double>(peak.pixel)},
                    {"minor_amplitude", fields.minor_amplitude.at<double>(peak.pixel)},
                    {"minor_phase", fields.minor_phase.at<double>(peak.pixel)}};
    keypoints.push_back(std::move(k));
  }
  return keypoints;
}

}  // namespace visatec::features
