#pragma once
// render_batch with what the render pool needs besides: a flag that stops the
// povray run from another thread, and how far a failed run got.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::sim::detail {

struct BatchControl {
  const std::atomic<bool>* cancel = nullptr;  // true: povray is killed, render_batch throws
  // The frames povray wrote; when render_batch throws, the view that failed
  // is the one after them (a parse error fails at the first frame).
  std::size_t frames_written = 0;
};

std::vector<cv::Mat> render_batch(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderOptions& options, BatchControl& control);

}  // namespace visatec::sim::detail
