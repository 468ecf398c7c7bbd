#pragma once
// The virtual camera for a closed loop: ONE povray process renders view after
// view, each pose given only when its view is asked for. POV-Ray 3.7 spends
// most of a short run starting and waiting (a 320x240 frame: 0.77 s wall for
// 0.02 s CPU); its animation mode parses and renders the next frame in the
// same process. The process runs a generated scene that, for frame N, waits
// for the file frame_N.inc (camera, lights, declarations: view_include of
// one pose), includes it and then the user scene. After a view povray runs
// on through its between-frames work (about 0.16 s of POV-Ray's own waiting)
// while the caller works on the image, and is stopped (SIGSTOP) when it
// reaches the wait for the next view, so that its wait loop burns no core.
//
//   sim::PersistentRenderer camera_sim("sim/scenes/workplace.pov", options);
//   for (...) cv::Mat image = camera_sim.render(camera, wMc);
//
// Each image is bit-identical to sim::render(scene, camera, wMc, options)
// (tests/sim/test_persistent_renderer.cpp), provided the scene does not read
// `clock` or `frame_number` (here clock is 0 and frame_number counts views).
// The scene, options and image size stay fixed for a process's life: a view
// of another size starts a new process, and so does a view asked for more
// than kLongestStop after povray was stopped: POV-Ray 3.7 does not survive a
// long stop in its wait loop (the loop's file_exists goes to its front end as
// a message; after a 20 s stop povray aborts on its message queue or fails
// with "Operation timed out"; 8 s stops passed). Not thread-safe: one view at a time.
#include <chrono>
#include <optional>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <thread>

#include <sys/types.h>

#include <opencv2/core.hpp>

#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec::sim {

class TemporaryDirectory;

class PersistentRenderer {
 public:
  static constexpr std::chrono::seconds kLongestStop{5};

  // Checks the scene (SimError); povray starts with the first view.
  PersistentRenderer(const std::filesystem::path& scene, const RenderOptions& options = {});
  // Stops povray (SIGTERM, then SIGKILL after 0.25 s), reaps it and removes the folder.
  ~PersistentRenderer();
  PersistentRenderer(const PersistentRenderer&) = delete;
  PersistentRenderer& operator=(const PersistentRenderer&) = delete;

  // One view, 8-bit BGR of camera.width x camera.height (distortion as in
  // sim::render). Throws SimError naming the scene and the cause when povray
  // cannot start, dies (its exit status or signal and its last output), fails
  // on the scene, or gives no image within options.timeout (it is killed
  // then). After a failure the process is gone and the next view starts a new one.
  cv::Mat render(const CameraModel& camera, const Pose& wMc);

  // The running povray, or -1: for tests and diagnostics.
  pid_t process_id() const { return pid_; }
  // Views rendered by the running process; 0 when none runs.
  std::int64_t views_in_process() const { return frame_; }

 private:
  void start(const CameraModel& ideal_camera);
  void stop();
  void stop_watching();
  cv::Mat render_ideal(const CameraModel& ideal_camera, const Pose& wMc);
  [[noreturn]] void fail(const std::string& why);

  std::filesystem::path scene_file_;
  RenderOptions options_;
  std::unique_ptr<TemporaryDirectory> folder_;
  pid_t pid_ = -1;
  int width_ = 0, height_ = 0;  // of the running process
  std::int64_t frame_ = 0;      // the next frame number
  // Forked povray and lives until it is reaped (its PR_SET_PDEATHSIG).
  std::thread owner_;
  std::atomic<bool> owner_cancel_{false};
  // Stops povray once it waits for the next view (between render calls), and
  // says when (read after the watcher is joined).
  std::thread watcher_;
  std::atomic<bool> watcher_cancel_{false};
  std::optional<std::chrono::steady_clock::time_point> stopped_at_;  // set while the watcher has povray stopped
};

}  // namespace visatec::sim
