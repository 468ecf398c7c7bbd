#pragma once
// Many views of one scene, rendered by several POV-Ray processes at once.
// POV-Ray 3.7 spends much of a short run waiting rather than computing (a
// 320x240 frame: 0.77 s wall for 0.02 s CPU), so one process after another
// leaves the cores idle; the pool keeps `processes` runs in flight, each a
// batch of consecutive views (render_batch's animation frames), until all
// views are done.
//
//   sim::RenderPoolOptions options;
//   options.render.declarations = {{"Background", 1}, {"Object", 1}};
//   ProgressBar bar("render");
//   options.progress = [&](std::size_t done, std::size_t total) { bar.update(done, total); };
//   std::vector<cv::Mat> images = sim::render_views(scene, camera, poses, options);
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::sim {

struct RenderPoolOptions {
  // POV-Ray processes in flight. 0: four per hardware thread (sim/README.md,
  // "Render pool": a povray run waits for much of its time, so on 2 cores 8
  // processes kept both busy over a 200-view training render, 4 did not quite).
  int processes = 0;
  // render.threads 0: each process gets hardware threads / processes (at
  // least 1), so that processes x threads does not oversubscribe the cores.
  RenderOptions render;
  // Called from the calling thread, with done = 0 first and done = total last.
  std::function<void(std::size_t done, std::size_t total)> progress;
  // Views per POV-Ray run. 0: chosen from the view and process counts
  // (render_pool_batches); a batch saves process start-up, too large a batch
  // leaves cores idle at the end.
  std::size_t views_per_process = 0;
};

// One image per pose, in the order of wMc, each bit-identical to
// render(scene, camera, wMc[i], options.render). The first failure (povray
// missing or dying, a scene error, a timeout) throws one SimError naming the
// scene and the view index; no new run starts, the running ones are killed
// and every temporary folder is removed before it returns. Thread-safe.
std::vector<cv::Mat> render_views(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderPoolOptions& options = {});

// The batch sizes render_views uses, in view order (they sum to `views`):
// `views_per_process` each when it is set, otherwise shrinking batches (a
// share of what is left over the processes, so the last runs end together).
std::vector<std::size_t> render_pool_batches(std::size_t views, std::size_t processes,
                                             std::size_t views_per_process = 0);

}  // namespace visatec::sim
