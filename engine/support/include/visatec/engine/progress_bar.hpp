#pragma once
// A one-line progress bar for long work (renders, training), redrawn in place
// on a terminal and silent otherwise, so logs and pipes stay clean:
//
//   ProgressBar bar("render");
//   for (std::size_t i = 0; i < n; ++i) { work(i); bar.update(i + 1, n); }
//
// Thread-safe; redraws at most ten times a second and always at the end.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace visatec {

class ProgressBar {
 public:
  // only_on_terminal false draws into any stream (tests, forced output).
  explicit ProgressBar(std::string label, std::FILE* stream = stderr, bool only_on_terminal = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done, std::size_t total);
  // Ends the line (once); the destructor does it too.
  void finish();
  bool enabled() const { return enabled_; }

  // "label [#####.....]  12/24  50%  6.0 s, 6 s left", `bar_width` cells.
  static std::string line(const std::string& label, std::size_t done, std::size_t total, double elapsed_seconds,
                          int bar_width = 30);

 private:
  std::string label_;
  std::FILE* stream_;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
  std::mutex mutex_;
};

}  // namespace visatec
