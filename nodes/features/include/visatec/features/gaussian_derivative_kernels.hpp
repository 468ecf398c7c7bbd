#pragma once
// Sampled Gaussian derivatives, the building block of Harris and the Cartesian
// invariants: g^(n)(x; sigma) = d^n/dx^n exp(-x^2 / 2 sigma^2) / (sqrt(2 pi) sigma).
#include <opencv2/core/mat.hpp>

namespace visatec::features {

// d^order/dx^order of the normalised 1D Gaussian at x (order 0..3).
double gaussian_derivative(double sigma, int order, double x);

// Half-width of the sampled kernels: ceil(truncate * sigma), at least 1.
int gaussian_kernel_radius(double sigma, double truncate = 4.0);

// A kernel for cv::sepFilter2D (which correlates): element t (t = -radius..radius)
// is g^(order)(-t), so filtering gives the convolution f * g^(order), i.e. the
// derivative of the smoothed image. Order 0 is renormalised to sum 1.
cv::Mat gaussian_derivative_correlation_kernel(double sigma, int order, double truncate = 4.0);

}  // namespace visatec::features
