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

void check(const StructureMultivectorOptions& p) {
  if (!(p.fine_scale > 0.0) || !(p.coarse_scale > p.fine_scale))
    throw std::invalid_argument("structure multivector: need 0 < fine_scale < coarse_scale");
  if (p.orientation_sigma < 0.0) throw std::invalid_argument("structure multivector: orientation_sigma must be >= 0");
  if (p.energy_sigma < 0.0) throw std::invalid_argument("structure multivector: energy_sigma must be >= 0");
}

// Two real filter outputs a, b from one complex inverse DFT of the spectrum
// times (Ha + i Hb): real part a, imaginary part b.
void inverse_pair(const cv::Mat& product, cv::Mat& a, cv::Mat& b) {
  cv::Mat result;
  cv::dft(product, result, cv::DFT_INVERSE | cv::DFT_SCALE);
  cv::Mat parts[2];
  cv::split(result, parts);
  parts[0].convertTo(a, CV_64F);
  parts[1].convertTo(b, CV_64F);
}
}  // namespace

StructureMultivectorFields structure_multivector(const cv::Mat& image, const StructureMultivectorOptions& p) {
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
  // Single precision DFTs: twice as fast as double, and 1e-6 relative error
  // is far below what the fields are used for.
  cv::Mat padded_float, spectrum;
  padded.convertTo(padded_float, CV_32F);
  cv::dft(padded_float, spectrum, cv::DFT_COMPLEX_OUTPUT);

  // The four filtered spectra in one pass over the frequencies, each pair of
  // real filters (a, b) combined as a + i b (see filter_pair); cos/sin of
  // multiples of phi from u / rho and v / rho, without trigonometric calls.
  cv::Mat odd1(spectrum.size(), CV_32FC2), even2(spectrum.size(), CV_32FC2), odd3(spectrum.size(), CV_32FC2),
      even0(spectrum.size(), CV_32FC2);
  const Complex i_unit(0, 1), minus_i(0, -1);
  using ComplexFloat = std::complex<float>;
  for (int y = 0; y < height; ++y) {
    const double v = (y <= height / 2 ? y : y - height) / double(height);
    // Nyquist row/column (even sizes): a real output needs a real response
    // there; the odd filters are imaginary, so they are zeroed at those frequencies.
    const bool nyquist_row = height % 2 == 0 && y == height / 2;
    const auto* s = spectrum.ptr<ComplexFloat>(y);
    auto* o1 = odd1.ptr<ComplexFloat>(y);
    auto* e2 = even2.ptr<ComplexFloat>(y);
    auto* o3 = odd3.ptr<ComplexFloat>(y);
    auto* e0 = even0.ptr<ComplexFloat>(y);
    for (int x = 0; x < width; ++x) {
      const double u = (x <= width / 2 ? x : x - width) / double(width);
      const double rho = std::sqrt(u * u + v * v);
      if (rho == 0.0) {
        o1[x] = e2[x] = o3[x] = e0[x] = 0.0f;  // the band-pass is zero at DC
        continue;
      }
      const double band = std::exp(-2 * kPi * p.fine_scale * rho) - std::exp(-2 * kPi * p.coarse_scale * rho);
      const double c1 = u / rho, s1 = v / rho;
      const double c2 = c1 * c1 - s1 * s1, s2 = 2 * c1 * s1;
      const double c3 = c1 * c2 - s1 * s2, s3 = s1 * c2 + c1 * s2;
      const Complex sb = Complex(s[x]) * band;
      const bool odd_zero = nyquist_row || (width % 2 == 0 && x == width / 2);
      // order 1: -i (cos, sin) B; order 3: -i (cos 3, sin 3) B; order 2: (cos 2, sin 2) B.
      o1[x] = odd_zero ? ComplexFloat(0) : ComplexFloat(sb * minus_i * (c1 + i_unit * s1));
      o3[x] = odd_zero ? ComplexFloat(0) : ComplexFloat(sb * minus_i * (c3 + i_unit * s3));
      e2[x] = ComplexFloat(sb * (c2 + i_unit * s2));
      e0[x] = ComplexFloat(sb);
    }
  }
  cv::Mat f0, f1x, f1y, f2c, f2s, f3c, f3s, unused;
  inverse_pair(odd1, f1x, f1y);
  inverse_pair(even2, f2c, f2s);
  inverse_pair(odd3, f3c, f3s);
  inverse_pair(even0, f0, unused);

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
        const Complex r1 = std::polar(1.0, -theta), r2 = r1 * r1, r3 = r2 * r1;
        const Complex a = r1 * c1;
        const Complex b = r3 * c3;
        const Complex c = r2 * c2;
        return Parts{theta, 0.5 * (e0 + c.real()), 0.5 * (a.real() + b.real()), 0.5 * (e0 - c.real()),
                     0.5 * (a.imag() - b.imag())};
      };
      Parts parts = steer(theta0);
      if (parts.pm * parts.pm + parts.qm * parts.qm > parts.pM * parts.pM + parts.qM * parts.qM)
        parts = steer(theta0 + 0.5 * kPi);
      double theta = std::fmod(parts.theta, kPi);
      if (theta < 0) theta += kPi;
      fields.orientation.at<double>(y, x) = theta;
      fields.major_amplitude.at<double>(y, x) = std::sqrt(parts.pM * parts.pM + parts.qM * parts.qM);
      fields.major_phase.at<double>(y, x) = std::atan2(parts.qM, parts.pM);
      fields.minor_amplitude.at<double>(y, x) = std::sqrt(parts.pm * parts.pm + parts.qm * parts.qm);
      fields.minor_phase.at<double>(y, x) = std::atan2(parts.qm, parts.pm);
    }
  return fields;
}

Keypoints structure_multivector_corners(const StructureMultivectorFields& fields,
                                        const StructureMultivectorOptions& p) {
  check(p);
  if (fields.minor_amplitude.empty() || fields.minor_amplitude.type() != CV_64FC1)
    throw std::invalid_argument("structure multivector corners: fields are empty or not CV_64F");
  cv::Mat energy = fields.minor_amplitude.mul(fields.minor_amplitude);
  if (p.energy_sigma > 0.0) cv::GaussianBlur(energy, energy, {0, 0}, p.energy_sigma, p.energy_sigma, cv::BORDER_REFLECT_101);
  const auto peaks = find_response_peaks(energy, p.threshold, p.nms_radius, std::max(1, p.nms_radius), p.max_keypoints);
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
