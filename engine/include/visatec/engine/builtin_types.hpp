#pragma once
// Value types every area shares: scalars, strings, vectors and OpenCV images.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "visatec/engine/value.hpp"

VISATEC_VALUE_TYPE(cv::Mat, "image")
VISATEC_VALUE_TYPE(bool, "bool")
VISATEC_VALUE_TYPE(std::int64_t, "int")
VISATEC_VALUE_TYPE(double, "float")
VISATEC_VALUE_TYPE(std::string, "string")
VISATEC_VALUE_TYPE(std::vector<double>, "float_list")
