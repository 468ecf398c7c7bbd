#include "visatec/features/point_feature_input.hpp"

#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace visatec::features {

namespace {
const char* depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8U";
    case CV_8S: return "8S";
    case CV_16U: return "16U";
    case CV_16S: return "16S";
    case CV_32S: return "32S";
    case CV_32F: return "32F";
    case CV_64F: return "64F";
    default: return "16F";
  }
}
}  // namespace

cv::Mat to_grey_double(const cv::Mat& image, std::string_view where) {
  const std::string place(where);
  if (image.empty()) throw std::invalid_argument(place + ": the input image is empty");
  const int depth = image.depth();
  double scale = 1.0;
  switch (depth) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F:
    case CV_64F: break;
    default:
      throw std::invalid_argument(place + ": unsupported image depth " + depth_name(depth) +
                                  " (expected 8U, 16U, 32F or 64F)");
  }
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4)
    throw std::invalid_argument(place + ": unsupported channel count " + std::to_string(channels) +
                                " (expected 1, 3 or 4)");
  if (channels == 1 && depth == CV_64F) return image;  // already what the algorithms read; they never write it
  cv::Mat grey;
  if (channels == 1) {
    grey = image;
  } else {
    cv::Mat as_float;
    image.convertTo(as_float, CV_32F);
    cv::cvtColor(as_float, grey, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  }
  cv::Mat result;
  grey.convertTo(result, CV_64F, scale);
  return result;
}

}  // namespace visatec::features
