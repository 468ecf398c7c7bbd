#pragma once
// Cartesian differential invariants up to order three (Florack et al.; seed 2.4,
// table 2.4): nine polynomials in the Gaussian derivatives ("local jet") that
// are invariant to rotations and translations of the image. Derivatives are
// sigma-normalised: L_{i1..in} is multiplied by sigma^n, so the invariants of
// one structure seen at matching scales agree.
#include <array>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "visatec/engine/formats/keypoints.hpp"

namespace visatec::features {

// The Gaussian-smoothed image and its derivatives at one point and scale
// (x = column, y = row).
struct GaussianJet {
  double l = 0, lx = 0, ly = 0, lxx = 0, lxy = 0, lyy = 0, lxxx = 0, lxxy = 0, lxyy = 0, lyyy = 0;
};

// The jet of a CV_64F grey image at a sub-pixel point, sigma-normalised,
// evaluated directly (no full-image convolution): kernels g^(n)(x0 - i) over
// +-6 sigma, image mirrored at its border (BORDER_REFLECT_101).
GaussianJet gaussian_jet(const cv::Mat& grey, cv::Point2d point, double sigma);

// IR1..IR9 of table 2.4, from the manifest (x, y) column with the Einstein
// convention and eps_12 = -eps_21 = 1:
//   IR1 = L                     IR2 = Li Li
//   IR3 = Lii Lj Lj - Lij Li Lj IR4 = -eps_ij Ljk Li Lk     IR5 = Li Lij Lj
//   IR6 = -eps_ij (Ljkl Li Lk Ll - Ljkk Li Ll Ll)   IR7 = Liij Lj Lk Lk - Lijk Li Lj Lk
//   IR8 = -eps_ij Ljkl Li Lk Ll IR9 = Lijk Li Lj Lk
// Reading chosen for IR6: the flattened seed prints "Ljkk Li Lj Lk", which the
// antisymmetric eps_ij would make vanish identically; Florack's and Schmid &
// Mohr's set (which the table cites) has Ljkk Li Ll Ll, used here. In gauge
// coordinates (w along the gradient, v = (-Ly, Lx)/|grad L|) these are
// L, Lw^2, Lvv Lw^2, -Lvw Lw^2, Lww Lw^2, Lvvv Lw^3, Lvvw Lw^3, -Lvww Lw^3, Lwww Lw^3
// (the seed's gauge column up to the sign convention of v).
using CartesianInvariants = std::array<double, 9>;
CartesianInvariants cartesian_invariants(const GaussianJet& jet);

// The invariants of every keypoint at every scale: an N x (9 * scales) CV_64F
// matrix, row n = keypoint n, columns IR1..IR9 of sigmas[0], then sigmas[1]...
// Accepts any image to_grey_double accepts (grey in [0, 1]).
cv::Mat cartesian_invariant_descriptors(const cv::Mat& image, const Keypoints& keypoints,
                                        const std::vector<double>& sigmas);

// Keypoints with the invariants as attributes "ir1".."ir9" (one scale) or
// "ir1_s0".."ir9_s<k>" (several; s<k> = sigmas[k]).
Keypoints with_cartesian_invariants(const Keypoints& keypoints, const cv::Mat& descriptors,
                                    const std::vector<double>& sigmas);

}  // namespace visatec::features
