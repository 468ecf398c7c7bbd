#pragma once
// Peak picking on a detector response image (Harris, structure multivector):
// thresholding, non-maximum suppression and sub-pixel refinement.
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace visatec::features {

struct ResponsePeak {
  cv::Point pixel;
  double value = 0.0;
};

// Local maxima of a CV_64F response above `min_value`, strongest first, no two
// closer than `radius` (Chebyshev distance; plateaus give one peak). Pixels
// within `border` of the image edge are skipped. `max_count` <= 0: all.
std::vector<ResponsePeak> find_response_peaks(const cv::Mat& response, double min_value, int radius,
                                              int border, int max_count);

// Sub-pixel peak from a quadratic fitted to the 3x3 neighbourhood (Newton step
// -H^-1 g); falls back to the pixel when the fit is not a maximum or the step
// leaves the pixel's neighbourhood.
cv::Point2d refine_peak_quadratic(const cv::Mat& response, cv::Point pixel);

// Sub-pixel peak by a separable Gauss fit (a parabola through the logarithms of
// the three samples along x and along y), for strictly positive responses.
cv::Point2d refine_peak_gaussian(const cv::Mat& response, cv::Point pixel);

}  // namespace visatec::features
