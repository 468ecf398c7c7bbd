#pragma once
// cv::parallel_for_ for loop bodies written in visatec: the same call, and under
// ThreadSanitizer the hand-over into and out of the body made visible to it.
//
// OpenCV runs the parts of the loop on oneTBB's workers and waits for them with
// oneTBB's header code compiled into libopencv_core, without TSan: TSan does not
// see that the call returns only after every part has ended, and reports the
// caller's next use of anything a part touched (the body's captures, a result
// the parts wrote) as a race with that part. Here each part releases, and the
// caller acquires once the call returns; parts get no ordering among themselves,
// so a race between two parts is still reported.
#include <type_traits>

#include <opencv2/core/utility.hpp>

#include "visatec/engine/sanitizers.hpp"

#ifdef VISATEC_THREAD_SANITIZER
extern "C" void __tsan_acquire(void* address);
extern "C" void __tsan_release(void* address);
#endif

namespace visatec {
namespace detail {

// The loop body OpenCV calls, owned by parallel_for below so that it outlives
// the acquire (cv::parallel_for_ with a lambda destroys its wrapper before it returns).
template <class Body>
class AnnotatedLoopBody final : public cv::ParallelLoopBody {
 public:
  explicit AnnotatedLoopBody(Body& body) : body_(body) {}
  void operator()(const cv::Range& part) const override {
#ifdef VISATEC_THREAD_SANITIZER
    __tsan_acquire(&started_);
#endif
    body_(part);
#ifdef VISATEC_THREAD_SANITIZER
    __tsan_release(&ended_);
#endif
  }
  // Only their addresses matter: TSan's synchronisation objects.
  mutable char started_ = 0, ended_ = 0;

 private:
  Body& body_;
};

}  // namespace detail

// body(const cv::Range& part) for parts of `range`, on OpenCV's thread pool, as
// cv::parallel_for_(range, body, stripes).
template <class Body>
void parallel_for(const cv::Range& range, Body&& body, double stripes = -1.0) {
  const detail::AnnotatedLoopBody<std::remove_reference_t<Body>> loop(body);
#ifdef VISATEC_THREAD_SANITIZER
  __tsan_release(&loop.started_);
#endif
  cv::parallel_for_(range, loop, stripes);
#ifdef VISATEC_THREAD_SANITIZER
  __tsan_acquire(&loop.ended_);
#endif
}

}  // namespace visatec
