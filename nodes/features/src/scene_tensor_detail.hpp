#pragma once
// Internal to visatec_features: the pieces of the scene-tensor detection shared by
// its source files (not installed).
#include <array>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "visatec/features/scene_tensor.hpp"

namespace visatec::features::detail {

// Work objects for calls that may run at once: take() a free one (or a new one from
// `make`), give_back() when done, so that their buffers outlive a call.
template <class T>
class ObjectPool {
 public:
  template <class Make>
  std::unique_ptr<T> take(Make make) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<T> object = std::move(free_.back());
        free_.pop_back();
        return object;
      }
    }
    return make();
  }
  void give_back(std::unique_ptr<T> object) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(object));
  }
  void clear() {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.clear();
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<T>> free_;
};

// Pixels of one row assembled together (table 2.2), one float lane each.
constexpr int kChunk = 16;

// Pixels analysed at once, one per lane of a vector of doubles (GCC vector
// extension: one AVX-512 register, two AVX2 registers).
constexpr int kPixelLanes = 8;
using PixelDoubles = double __attribute__((vector_size(8 * kPixelLanes)));
using PixelMask = long long __attribute__((vector_size(8 * kPixelLanes)));

void top_singular_values_lanes(const PixelDoubles m[36], PixelDoubles basis[18], int count,
                               double out[kPixelLanes][3]);

// S22 analysed at one pixel: the rank measure (eq. 2.16) and the response c2 |S22|.
struct AnalysedPixel {
  float response = 0.0f, norm = 0.0f;
  cv::Vec3f rank;
};

// Pixels waiting for their singular values, analysed kPixelLanes at a time; each
// lane's basis carries over to the next batch (warm start).
struct PixelBatch {
  PixelDoubles m[36];
  PixelDoubles basis[18];
  float norms[kPixelLanes];
  int count = 0;
  PixelBatch() {
    for (int e = 0; e < 18; ++e) basis[e] = PixelDoubles{};
    for (int c = 0; c < 3; ++c) basis[c * 6 + c] = PixelDoubles{} + 1.0;
  }
  bool full() const { return count == kPixelLanes; }
  // Adds the pixel `offset` of an assembled block, with its |S22|.
  void add(const float block[36][kChunk], int offset, float norm) {
    for (int e = 0; e < 36; ++e) m[e][count] = block[e][offset];
    norms[count] = norm;
    ++count;
  }
  // The pixels added, analysed in order into out[0, count); empties the batch and
  // returns how many there were.
  int run(AnalysedPixel out[kPixelLanes]) {
    double values[kPixelLanes][3];
    top_singular_values_lanes(m, basis, count, values);
    const int analysed = count;
    for (int k = 0; k < analysed; ++k) {
      const RankMeasure c = rank_measure(values[k][0], values[k][1], values[k][2]);
      out[k] = {float(c.c2 * norms[k]), norms[k], cv::Vec3f(float(c.c1), float(c.c2), float(c.c3))};
    }
    count = 0;
    return analysed;
  }
};

// refine_lines on the tensor's three CV_32F planes (a, b, c).
bool refine_lines_on_planes(const std::array<cv::Mat, 3>& planes, const CompactSceneTensor& tensor,
                            const SceneTensorWindow& window, cv::Point2d offset, int iterations,
                            std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing);

}  // namespace visatec::features::detail
