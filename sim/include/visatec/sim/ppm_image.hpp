#pragma once
// The binary PPM (P6) images POV-Ray writes with +FP. Read here rather than
// through OpenCV imgcodecs, so that the simulator, and every module over it,
// does not load imgcodecs and the image libraries behind it.

#include <filesystem>

#include <opencv2/core.hpp>

namespace visatec::sim {

// An 8-bit BGR image (16-bit files, maxval above 255, give CV_16UC3), as
// cv::imread(path, cv::IMREAD_UNCHANGED) would return it. A missing,
// truncated or malformed file throws SimError naming the file and the cause.
cv::Mat read_ppm(const std::filesystem::path& path);

}  // namespace visatec::sim
