#pragma once
// Input checks shared by the point feature extractors: every algorithm works on
// a single-channel double image scaled to [0, 1] (8-bit / 255, 16-bit / 65535,
// float as given), so thresholds mean the same whatever the camera delivers.
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace visatec::features {

// Grey CV_64F copy of `image` (BGR/BGRA converted to grey). Throws
// std::invalid_argument naming `where` for an empty image, an unsupported depth
// (only 8U, 16U, 32F, 64F) or an unsupported channel count (only 1, 3, 4).
cv::Mat to_grey_double(const cv::Mat& image, std::string_view where);

}  // namespace visatec::features
