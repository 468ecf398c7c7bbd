#pragma once
// Progress of long work: a bar redrawn in place on a terminal (stderr), or a
// log line every tenth of the way when stderr is a file or a pipe.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace visatec::knowledge {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  // Safe from several threads.
  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool terminal_ = false;
  bool drawn_ = false;
  std::size_t last_decile_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
};

}  // namespace visatec::knowledge
