#include "decision_map.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace visatec::classify::experiments {

namespace {

// Two classes: white and black (fig. 3.3); more: light colours.
cv::Vec3b region_colour(int label, int classes) {
  if (classes == 2) return label == 0 ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0);
  static const cv::Vec3b colours[] = {{120, 120, 240}, {240, 170, 110}, {130, 220, 130}, {220, 130, 220}};
  return colours[label % 4];
}

cv::Scalar sample_colour(int label, int classes) {
  if (classes == 2) return label == 0 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
  static const cv::Scalar colours[] = {{30, 30, 170}, {170, 80, 20}, {30, 120, 30}, {130, 30, 130}};
  return colours[label % 4];
}

}  // namespace

cv::Mat decision_map(const Classifier& classifier, const MapFrame& f, const PlanePoint& point, double reliable) {
  const Eigen::Index pixels = Eigen::Index(f.width) * f.height;
  Eigen::MatrixXd x(pixels, classifier.inputs());
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      const double u = f.u0 + (f.u1 - f.u0) * (c + 0.5) / f.width;
      const double v = f.v1 - (f.v1 - f.v0) * (r + 0.5) / f.height;
      x.row(Eigen::Index(r) * f.width + c) = point(u, v).transpose();
    }
  const auto decisions = classifier.predict(x);
  cv::Mat map(f.height, f.width, CV_8UC3);
  const int classes = int(classifier.class_names.size());
  for (int r = 0; r < f.height; ++r)
    for (int c = 0; c < f.width; ++c) {
      const auto& d = decisions[std::size_t(r) * f.width + c];
      map.at<cv::Vec3b>(r, c) =
          d.decided && d.confidence >= reliable ? region_colour(d.label, classes) : cv::Vec3b(128, 128, 128);
    }
  return map;
}

void draw_samples(cv::Mat& map, const MapFrame& f, const std::vector<cv::Point2d>& uv, const std::vector<int>& labels,
                  int classes) {
  const int radius = std::max(2, f.width / 160);
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const cv::Point p(int((uv[i].x - f.u0) / (f.u1 - f.u0) * f.width),
                      int((f.v1 - uv[i].y) / (f.v1 - f.v0) * f.height));
    const cv::Scalar fill = sample_colour(labels[i], classes);
    // Two classes: a white disc with a black rim on white regions and the reverse.
    const cv::Scalar rim = classes == 2 && labels[i] == 1 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
    cv::circle(map, p, radius, fill, cv::FILLED, cv::LINE_AA);
    cv::circle(map, p, radius, rim, 1, cv::LINE_AA);
  }
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write '" + file.string() + "'");
}

}  // namespace visatec::classify::experiments
