#include "visatec/knowledge/grey_image.hpp"

#include <string>

#include <opencv2/imgproc.hpp>

#include "visatec/knowledge/knowledge_error.hpp"

namespace visatec::knowledge {

cv::Mat grey_image(const cv::Mat& image, std::string_view estimator) {
  if (image.empty()) throw KnowledgeError(std::string(estimator) + ": empty image");
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return grey;
}

}  // namespace visatec::knowledge
