#pragma once
// The structure multivector (Felsberg & Sommer; seed 2.6): a steerable filter of
// circular harmonics of order 0..3 under a difference-of-Poisson band-pass
// (seed 2.5.3, eq. 2.71), which models the local signal as two perpendicular
// 1D signals, a major one along the local orientation and a minor one across
// it, each with an amplitude and a (Hilbert) phase. The minor amplitude is high
// at intrinsically 2D structure: corners are where the minor energy exceeds
// epsilon, located sub-pixel by a Gauss fit.
//
// Frequency responses (u = (u1, u2) in cycles/pixel, rho = |u|, phi = atan2(u2, u1)):
//   B(rho) = exp(-2 pi f rho) - exp(-2 pi c rho)   (fine f < coarse c: Poisson
//            kernels l_s have the transform exp(-2 pi s rho))
//   order 0: B                  -> f0
//   order 1: -i (cos phi, sin phi) B   (Riesz transform, conjugate Poisson) -> f1
//   order 2: (cos 2phi, sin 2phi) B    -> f2
//   order 3: -i (cos 3phi, sin 3phi) B -> f3
// For two perpendicular signals (major along theta with even/odd parts pM, qM;
// minor along theta + pi/2 with pm, qm), writing vectors as complex numbers:
//   f0 = pM + pm, f1 = e^{i theta}(qM + i qm), f2 = e^{2i theta}(pM - pm),
//   f3 = e^{3i theta}(qM - i qm).
// Hence f1 f3 + f2^2 = e^{4i theta}(qM^2 + qm^2 + (pM - pm)^2): the orientation
// (modulo pi/2, the model's own symmetry) is a quarter of its argument; of the
// two candidates the one with the larger amplitude along it is the major
// orientation. The parts then follow by steering (the overdetermined odd parts
// are averaged).
#include <string>

#include <opencv2/core/mat.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

struct StructureMultivectorOptions {
  double fine_scale = 1.0;         // Poisson scale f, pixels
  double coarse_scale = 2.0;       // Poisson scale c > f, pixels
  double orientation_sigma = 1.0;  // Gaussian smoothing of the 4-theta vector field; 0: none
  double threshold = 5e-4;         // minimum minor energy (grey in [0, 1]) for a corner: the seed's epsilon
  // Gaussian smoothing of the minor energy before peak picking, pixels; 0:
  // none. Where the orientation is ill-defined (at the apex itself) the steered
  // minor amplitude is ragged, with several close maxima; smoothing makes the
  // peak (and its Gauss fit) stable under sub-pixel shifts, at the price of a
  // consistent offset of about 2.4 px along the bisector into the corner's
  // inside (measured on rendered squares, see the tests).
  double energy_sigma = 2.0;
  int nms_radius = 3;
  bool subpixel = true;   // Gauss fit; false: pixel positions
  int max_keypoints = 0;  // strongest first; <= 0: all

  template <class Schema>
  static void describe(Schema& s) {
    using O = StructureMultivectorOptions;
    s.field("fine_scale", &O::fine_scale, "fine Poisson scale f, pixels").range(0.1, 50);
    s.field("coarse_scale", &O::coarse_scale, "coarse Poisson scale c > f, pixels").range(0.2, 100);
    s.field("orientation_sigma", &O::orientation_sigma, "smoothing of the orientation field, pixels; 0: none")
        .range(0, 20);
    s.field("threshold", &O::threshold,
            "minimum minor energy of a corner (the seed's epsilon), absolute: grey in [0, 1]")
        .minimum(0);
    s.field("energy_sigma", &O::energy_sigma, "smoothing of the minor energy before peak picking, pixels; 0: none")
        .range(0, 20);
    s.field("nms_radius", &O::nms_radius, "non-maximum suppression radius, pixels").range(1, 100);
    s.field("subpixel", &O::subpixel, "Gauss-fit sub-pixel positions; false: pixel maxima");
    s.field("max_keypoints", &O::max_keypoints, "keep the strongest N; 0: all").range(0, 1000000);
    s.rule("coarse_scale", [](const O& o) -> std::string {
      return o.coarse_scale > o.fine_scale ? "" : "must exceed fine_scale";
    });
  }
};

struct StructureMultivectorFields {
  cv::Mat orientation;      // radians in [0, pi), of the major signal's normal (gradient direction)
  cv::Mat major_amplitude;  // sqrt(pM^2 + qM^2)
  cv::Mat major_phase;      // atan2(qM, pM) in (-pi, pi]
  cv::Mat minor_amplitude;
  cv::Mat minor_phase;
};  // all CV_64F, image size

// The five fields of a grey image (any depth to_grey_double accepts).
StructureMultivectorFields structure_multivector(const cv::Mat& image, const StructureMultivectorOptions& parameters);

// Corners from the fields: response = (smoothed) minor energy; attributes "orientation",
// "major_amplitude", "major_phase", "minor_amplitude", "minor_phase".
Keypoints structure_multivector_corners(const StructureMultivectorFields& fields,
                                        const StructureMultivectorOptions& parameters);

inline Keypoints structure_multivector_corners(const cv::Mat& image, const StructureMultivectorOptions& parameters) {
  return structure_multivector_corners(structure_multivector(image, parameters), parameters);
}

}  // namespace visatec::features
