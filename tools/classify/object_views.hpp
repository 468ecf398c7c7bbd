#pragma once
// Seed 3.1.4, fig. 3.4: 360 top views of each object in 1-degree steps, the
// object detected, cropped and scaled to 35 x 35 pixels. The views come from
// the POV-Ray camera (sim/): the power socket, the motor housing and the milk
// carton of the workplace scene on black velvet.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "experiments.hpp"

namespace visatec::classify::experiments {

struct ObjectViews {
  std::string name;
  std::vector<cv::Mat> renders;  // 8-bit BGR, one per degree
  Eigen::MatrixXd crops;         // one 35 x 35 crop a row (1225 grey values in 0..1)
};

// Renders what is not cached under settings.output/views yet (the three
// objects concurrently, one povray batch each) and crops every view.
std::vector<ObjectViews> object_views(const Settings& settings, Progress& progress);

// The object's bounding square (the largest bright blob), cut out with a
// black margin where it leaves the image and scaled to size x size, grey 0..1.
cv::Mat crop_object(const cv::Mat& view, int size = 35);

}  // namespace visatec::classify::experiments
