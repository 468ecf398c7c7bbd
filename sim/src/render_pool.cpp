#include "visatec/sim/render_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

#include "povray_batch.hpp"
#include "visatec/sim/sim_error.hpp"

namespace visatec::sim {
namespace {

// Processes per hardware thread when RenderPoolOptions::processes is 0
// (measured, sim/README.md "Render pool").
constexpr std::size_t kProcessesPerHardwareThread = 4;
// Automatic batches: a 1/kShareDivisor share of the views left per process,
// so batches shrink towards the end and the last runs finish close together.
constexpr std::size_t kShareDivisor = 2;

std::size_t hardware_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

struct Batch {
  std::size_t first = 0;
  std::size_t count = 0;
};

// What the workers share with the calling thread.
struct PoolState {
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t done = 0;                // views rendered
  std::size_t running = 0;             // workers still going
  std::optional<std::string> failure;  // the first one only
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> next_batch{0};
};

std::string view_range(const Batch& batch) {
  if (batch.count == 1) return "";
  return " (views " + std::to_string(batch.first) + "-" + std::to_string(batch.first + batch.count - 1) +
         " in one povray run)";
}

}  // namespace

std::vector<std::size_t> render_pool_batches(std::size_t views, std::size_t processes, std::size_t views_per_process) {
  processes = std::max<std::size_t>(processes, 1);
  std::vector<std::size_t> sizes;
  for (std::size_t left = views; left > 0;) {
    const std::size_t share = (left + kShareDivisor * processes - 1) / (kShareDivisor * processes);
    const std::size_t size = std::min(left, views_per_process > 0 ? views_per_process : share);
    sizes.push_back(size);
    left -= size;
  }
  return sizes;
}

std::vector<cv::Mat> render_views(const std::filesystem::path& scene, const CameraModel& camera,
                                  const std::vector<Pose>& wMc, const RenderPoolOptions& options) {
  if (options.processes < 0)
    throw SimError("render_views: processes must be 0 (automatic) or more, not " + std::to_string(options.processes));
  const std::size_t total = wMc.size();
  if (options.progress) options.progress(0, total);
  if (total == 0) return {};

  std::size_t processes =
      options.processes > 0 ? std::size_t(options.processes) : kProcessesPerHardwareThread * hardware_threads();
  std::vector<Batch> batches;
  for (std::size_t first = 0; const std::size_t count : render_pool_batches(total, processes, options.views_per_process)) {
    batches.push_back({first, count});
    first += count;
  }
  processes = std::min(processes, batches.size());
  RenderOptions render = options.render;
  if (render.threads <= 0) render.threads = int(std::max<std::size_t>(1, hardware_threads() / processes));
  spdlog::debug("sim: {} views of {} in {} povray runs, {} at a time, {} threads each", total, scene.string(),
                batches.size(), processes, render.threads);

  std::vector<cv::Mat> images(total);
  PoolState state;
  const auto work = [&] {
    for (;;) {
      if (state.cancel) break;
      const std::size_t index = state.next_batch.fetch_add(1);
      if (index >= batches.size()) break;
      const Batch batch = batches[index];
      const std::vector<Pose> poses(wMc.begin() + std::ptrdiff_t(batch.first),
                                    wMc.begin() + std::ptrdiff_t(batch.first + batch.count));
      detail::BatchControl control{.cancel = &state.cancel};
      try {
        auto rendered = detail::render_batch(scene, camera, poses, render, control);
        // Each worker writes its own slots; the lock below publishes them.
        for (std::size_t i = 0; i < batch.count; ++i) images[batch.first + i] = std::move(rendered[i]);
        std::lock_guard<std::mutex> lock(state.mutex);
        state.done += batch.count;
      } catch (const std::exception& error) {
        std::lock_guard<std::mutex> lock(state.mutex);
        // The others see the flag and are killed; their "cancelled" is no news.
        if (!state.failure && !state.cancel) {
          const std::size_t view = batch.first + std::min(control.frames_written, batch.count - 1);
          state.failure = "render_views: view index " + std::to_string(view) + " of " + std::to_string(total) +
                          " views of scene " + scene.string() + " failed" + view_range(batch) + ": " + error.what();
        }
        state.cancel = true;
      }
      state.changed.notify_one();
    }
    std::lock_guard<std::mutex> lock(state.mutex);
    --state.running;
    state.changed.notify_one();
  };

  std::vector<std::thread> workers;
  // Every path out (a failure, a throwing progress callback) stops and joins
  // the workers first: their povray runs are killed and their folders removed.
  struct JoinWorkers {
    PoolState& state;
    std::vector<std::thread>& workers;
    ~JoinWorkers() {
      state.cancel = true;
      for (auto& worker : workers)
        if (worker.joinable()) worker.join();
    }
  } join_workers{state, workers};
  state.running = processes;
  for (std::size_t i = 0; i < processes; ++i) {
    try {
      workers.emplace_back(work);
    } catch (...) {  // no thread: the ones that started take on its share
      std::lock_guard<std::mutex> lock(state.mutex);
      --state.running;
      if (workers.empty()) throw SimError("render_views: cannot start a worker thread");
    }
  }

  std::size_t reported = 0;
  std::unique_lock<std::mutex> lock(state.mutex);
  for (;;) {
    state.changed.wait(lock, [&] { return state.failure || state.running == 0 || state.done != reported; });
    if (state.failure) break;
    const std::size_t done = state.done;
    if (done != reported && options.progress) {
      lock.unlock();
      options.progress(done, total);
      lock.lock();
    }
    reported = done;
    if (state.running == 0) break;
  }
  std::optional<std::string> failure = state.failure;
  lock.unlock();
  if (failure) {
    state.cancel = true;
    for (auto& worker : workers) worker.join();
    throw SimError(*failure);
  }
  if (reported != total) throw SimError("render_views: " + std::to_string(total - reported) + " views of " +
                                        scene.string() + " were not rendered");
  return images;
}

}  // namespace visatec::sim
