// visatec::parallel_for: cv::parallel_for_'s parts in every build (under TSan on
// oneTBB), and the TSan-only OpenCV thread setting that tests/main.cpp applies.
#include <catch2/catch.hpp>

#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "visatec/engine/parallel_for.hpp"

namespace {

std::vector<cv::Range> parts_of(const cv::Range& range, double stripes) {
  std::mutex mutex;
  std::vector<cv::Range> parts;
  visatec::parallel_for(range, [&](const cv::Range& part) {
    std::lock_guard<std::mutex> lock(mutex);
    parts.push_back(part);
  }, stripes);
  return parts;
}

// How often each element of `range` is in one of `parts`.
std::vector<int> coverage(const cv::Range& range, const std::vector<cv::Range>& parts) {
  std::vector<int> seen(range.size(), 0);
  for (const cv::Range& part : parts)
    for (int i = part.start; i < part.end; ++i)
      if (i >= range.start && i < range.end) ++seen[i - range.start];
  return seen;
}

}  // namespace

TEST_CASE("parallel_for gives every element of the range to exactly one part") {
  const cv::Range range(5, 42);
  for (const double stripes : {-1.0, 1.0, 3.0, 7.0, 37.0, 100.0}) {
    INFO("stripes " << stripes);
    const std::vector<cv::Range> parts = parts_of(range, stripes);
    CHECK(coverage(range, parts) == std::vector<int>(range.size(), 1));
    int elements = 0;
    for (const cv::Range& part : parts) {
      CHECK(part.start >= range.start);
      CHECK(part.end <= range.end);
      CHECK(part.start < part.end);
      elements += part.size();
    }
    CHECK(elements == range.size());  // nothing outside the range either
  }
  CHECK(parts_of(range, 1.0) == std::vector<cv::Range>{range});
  CHECK(parts_of(cv::Range(3, 4), 8.0) == std::vector<cv::Range>{cv::Range(3, 4)});
  CHECK(parts_of(cv::Range(3, 3), 8.0).empty());
}

TEST_CASE("parallel_for splits at cv::parallel_for_'s stripe boundaries") {
  // 10 elements in 4 stripes: stripe s starts at round(s * 10 / 4) = 0, 3, 5, 8.
  // A part may hold several neighbouring stripes (or all of them on one thread).
  const std::set<int> boundaries{0, 3, 5, 8, 10};
  const std::vector<cv::Range> parts = parts_of(cv::Range(0, 10), 4.0);
  REQUIRE_FALSE(parts.empty());
  CHECK(parts.size() <= 4);
  for (const cv::Range& part : parts) {
    CHECK(boundaries.count(part.start) == 1);
    CHECK(boundaries.count(part.end) == 1);
  }
  CHECK(coverage(cv::Range(0, 10), parts) == std::vector<int>(10, 1));
}

TEST_CASE("an exception in a part of parallel_for reaches the caller") {
  CHECK_THROWS_AS(visatec::parallel_for(cv::Range(0, 64), [](const cv::Range& part) {
    if (part.start <= 20 && 20 < part.end) throw std::runtime_error("element 20");
  }), std::runtime_error);
}

TEST_CASE("OpenCV's own parallel loops run on the calling thread under ThreadSanitizer only") {
  // cv::parallel_for_ itself, as OpenCV's functions call it.
  std::mutex mutex;
  std::vector<cv::Range> parts;
  std::set<std::thread::id> threads;
  cv::parallel_for_(cv::Range(0, 64), [&](const cv::Range& part) {
    std::lock_guard<std::mutex> lock(mutex);
    parts.push_back(part);
    threads.insert(std::this_thread::get_id());
  }, 8.0);
  CHECK(coverage(cv::Range(0, 64), parts) == std::vector<int>(64, 1));
#ifdef VISATEC_THREAD_SANITIZER
  // cv::setNumThreads(0) in tests/main.cpp: the body once over the whole range.
  CHECK(parts == std::vector<cv::Range>{cv::Range(0, 64)});
  CHECK(threads == std::set<std::thread::id>{std::this_thread::get_id()});
#else
  CHECK(parts.size() <= 8);
#endif
}
