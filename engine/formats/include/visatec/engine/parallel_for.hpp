#pragma once
// cv::parallel_for_ for loop bodies written in visatec, and the one place that
// says how OpenCV's threads run under ThreadSanitizer.
//
// OpenCV runs its parallel loops on oneTBB's workers and waits for them with
// oneTBB header code compiled into libopencv_core, without TSan: TSan does not
// see that a loop returns only after its parts have ended, and reports the
// caller's next use of what a part touched (a buffer a part allocated, the
// task_group_context on the caller's stack) as a race with that part. So under
// TSan OpenCV's own loops (cv::moments, cv::GaussianBlur, ...) run on the
// calling thread (configure_threads_for_sanitizer), and visatec's loops run on
// oneTBB directly, whose every hand-over the instrumented libtbb and these
// TSan-compiled headers show; races between their parts are still reported.
// The Release build is cv::parallel_for_ unchanged.
#include <type_traits>

#include <opencv2/core/utility.hpp>

#include "visatec/engine/sanitizers.hpp"

namespace visatec {
namespace detail {

// The loop body as OpenCV's interface, holding a reference: no copy of the
// caller's callable (cv::parallel_for_'s std::function overload would copy it).
template <class Body>
class LoopBody final : public cv::ParallelLoopBody {
 public:
  explicit LoopBody(Body& body) : body_(body) {}
  void operator()(const cv::Range& part) const override { body_(part); }

 private:
  Body& body_;
};

#ifdef VISATEC_THREAD_SANITIZER
// body over `range` split into parts as cv::parallel_for_ splits it by
// `stripes`, with tbb::parallel_for (engine/formats/src/parallel_for.cpp,
// built only under TSan).
void parallel_for_on_tbb(const cv::Range& range, const cv::ParallelLoopBody& body, double stripes);
#endif

}  // namespace detail

// body(const cv::Range& part) for parts of `range`, on OpenCV's thread pool, as
// cv::parallel_for_(range, body, stripes); under TSan on oneTBB, split alike.
template <class Body>
void parallel_for(const cv::Range& range, Body&& body, double stripes = -1.0) {
  const detail::LoopBody<std::remove_reference_t<Body>> loop(body);
#ifdef VISATEC_THREAD_SANITIZER
  detail::parallel_for_on_tbb(range, loop, stripes);
#else
  cv::parallel_for_(range, loop, stripes);
#endif
}

// Call first in main() of every program the tests run: under TSan OpenCV's own
// parallel loops then run their body on the calling thread (cv::setNumThreads(0):
// cv::parallel_for_ calls the body once over the whole range, whatever the
// backend). Does nothing in other builds.
inline void configure_threads_for_sanitizer() {
#ifdef VISATEC_THREAD_SANITIZER
  cv::setNumThreads(0);
#endif
}

}  // namespace visatec
