#include "visatec/knowledge/render_views.hpp"

#include <algorithm>

#include "visatec/sim/render.hpp"

namespace visatec::knowledge {

std::vector<cv::Mat> render_training_views(const std::filesystem::path& scene, const CameraModel& camera,
                                           const std::vector<Pose>& wMc, const sim::RenderOptions& options,
                                           const RenderProgress& progress) {
  // Batches: one povray process per chunk saves its start-up, and the chunks
  // report progress. (The render pool keeps several in flight.)
  constexpr std::size_t kChunk = 16;
  std::vector<cv::Mat> images;
  images.reserve(wMc.size());
  if (progress) progress(0, wMc.size());
  for (std::size_t first = 0; first < wMc.size(); first += kChunk) {
    const std::vector<Pose> chunk(wMc.begin() + std::ptrdiff_t(first),
                                  wMc.begin() + std::ptrdiff_t(std::min(wMc.size(), first + kChunk)));
    for (cv::Mat& image : sim::render_batch(scene, camera, chunk, options)) images.push_back(std::move(image));
    if (progress) progress(images.size(), wMc.size());
  }
  return images;
}

}  // namespace visatec::knowledge
