#pragma once
// Decision maps as in seed fig. 3.3: each pixel of a plane through feature
// space coloured by the class the classifier gives it, grey where the
// decision is unreliable, with the training samples on top.
#include <filesystem>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "visatec/classify/classifier.hpp"

namespace visatec::classify::experiments {

struct MapFrame {
  double u0 = -1, u1 = 1, v0 = -1, v1 = 1;  // the plane's coordinates at the image's left, right, bottom, top
  int width = 400, height = 400;
};

// The feature vector at plane coordinates (u, v).
using PlanePoint = std::function<Eigen::VectorXd(double u, double v)>;

// Unreliable: confidence below `reliable` (1 - 2 max |output - code|), or an
// output pattern that is no class's code.
cv::Mat decision_map(const Classifier& classifier, const MapFrame& frame, const PlanePoint& point,
                     double reliable = 0.5);

// Samples as small discs: (u, v) of each and its class.
void draw_samples(cv::Mat& map, const MapFrame& frame, const std::vector<cv::Point2d>& uv,
                  const std::vector<int>& labels, int classes);

void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace visatec::classify::experiments
