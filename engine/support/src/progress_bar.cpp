#include "visatec/engine/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace visatec {

ProgressBar::ProgressBar(std::string label, std::FILE* stream, bool only_on_terminal)
    : label_(std::move(label)),
      stream_(stream),
      enabled_(stream != nullptr && (!only_on_terminal || ::isatty(::fileno(stream)) == 1)),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::line(const std::string& label, std::size_t done, std::size_t total, double elapsed_seconds,
                              int bar_width) {
  const double fraction = total == 0 ? 1.0 : std::min(1.0, double(done) / double(total));
  const int filled = int(std::floor(fraction * bar_width));
  std::string text = label + " [" + std::string(std::size_t(filled), '#') +
                     std::string(std::size_t(std::max(0, bar_width - filled)), '.') + "] ";
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, "%zu/%zu %3d%%  %.1f s", done, total, int(std::floor(fraction * 100)),
                elapsed_seconds);
  text += numbers;
  // Time left from the rate so far, once there is one.
  if (done > 0 && done < total) {
    std::snprintf(numbers, sizeof numbers, ", %.0f s left", elapsed_seconds / double(done) * double(total - done));
    text += numbers;
  }
  return text;
}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // \r and clear to the end of the line: redraw in place.
  std::fprintf(stream_, "\r%s\033[K", line(label_, done, total, elapsed).c_str());
  std::fflush(stream_);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (drawn_) {
    std::fputc('\n', stream_);
    std::fflush(stream_);
  }
}

}  // namespace visatec
