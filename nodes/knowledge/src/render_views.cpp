#include "visatec/knowledge/render_views.hpp"

#include "visatec/sim/render_pool.hpp"

namespace visatec::knowledge {

std::vector<cv::Mat> render_training_views(const std::filesystem::path& scene, const CameraModel& camera,
                                           const std::vector<Pose>& wMc, const sim::RenderOptions& options,
                                           const RenderProgress& progress) {
  // The render pool keeps POV-Ray processes (batches of views) in flight on
  // every core; each view is bit-identical to one rendered alone.
  sim::RenderPoolOptions pool;
  pool.render = options;
  pool.progress = progress;
  return sim::render_views(scene, camera, wMc, pool);
}

}  // namespace visatec::knowledge
