#include "visatec/knowledge/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

#include <spdlog/spdlog.h>

namespace visatec::knowledge {

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), terminal_(::isatty(2) == 1) {}

ProgressBar::~ProgressBar() {
  if (terminal_ && drawn_) std::fputc('\n', stderr);
}

void ProgressBar::update(std::size_t done, std::size_t total) {
  std::lock_guard lock(mutex_);
  if (total == 0) return;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? double(done) / seconds : 0.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = int(kWidth * done / total);
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu %.1f/s ", label_.c_str(), std::string(std::size_t(filled), '#').c_str(),
                 std::string(std::size_t(kWidth - filled), '.').c_str(), done, total, rate);
    std::fflush(stderr);
    drawn_ = true;
    return;
  }
  const std::size_t decile = 10 * done / total;
  if (decile > last_decile_ || done == total) {
    last_decile_ = decile;
    spdlog::info("{}: {}/{} ({:.1f}/s)", label_, done, total, rate);
  }
}

}  // namespace visatec::knowledge
