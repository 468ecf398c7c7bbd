#include "visatec/engine/parallel_for.hpp"

// Only under ThreadSanitizer (parallel_for.hpp says why); engine/formats/CMakeLists.txt
// links oneTBB then.
#ifdef VISATEC_THREAD_SANITIZER
#include <algorithm>
#include <cstdint>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

namespace visatec::detail {

void parallel_for_on_tbb(const cv::Range& range, const cv::ParallelLoopBody& body, double stripes) {
  if (range.empty()) return;
  const int length = range.end - range.start;
  // cv::parallel_for_'s split (modules/core/src/parallel.cpp, OpenCV 4.6): `stripes`
  // parts, at most one per element, one per element when not positive; stripe s
  // starts at element start + round(s * length / stripes).
  const int count = cvRound(stripes <= 0 ? double(length) : std::min(std::max(stripes, 1.0), double(length)));
  if (length == 1 || count <= 1) {
    body(range);
    return;
  }
  const auto boundary = [&](int stripe) {
    if (stripe >= count) return range.end;
    return int(range.start + (std::uint64_t(stripe) * std::uint64_t(length) + std::uint64_t(count / 2)) / std::uint64_t(count));
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, count), [&](const tbb::blocked_range<int>& part) {
    body(cv::Range(boundary(part.begin()), boundary(part.end())));
  });
}

}  // namespace visatec::detail
#endif
