#pragma once
// The one place the knowledge area renders: every training and test view goes
// through render_training_views, over the render pool (sim/render_pool.hpp).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::knowledge {

using RenderProgress = std::function<void(std::size_t done, std::size_t total)>;

// One image per camera pose wMc, in order. Throws sim::SimError.
std::vector<cv::Mat> render_training_views(const std::filesystem::path& scene, const CameraModel& camera,
                                           const std::vector<Pose>& wMc, const sim::RenderOptions& options,
                                           const RenderProgress& progress = {});

}  // namespace visatec::knowledge
