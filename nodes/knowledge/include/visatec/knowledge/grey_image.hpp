#pragma once
// An estimator's query or training image as 8-bit grey: BGR and BGRA are
// converted, other depths scaled to 8 bits as OpenCV converts them.
#include <string_view>

#include <opencv2/core.hpp>

namespace visatec::knowledge {

// Throws KnowledgeError "<estimator>: empty image" for an empty image.
cv::Mat grey_image(const cv::Mat& image, std::string_view estimator);

}  // namespace visatec::knowledge
