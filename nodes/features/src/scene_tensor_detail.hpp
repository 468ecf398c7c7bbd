#pragma once
// Internal to visatec_features: the pieces of the scene-tensor detection shared by
// its source files (not installed).
#include <array>

#include <opencv2/core/mat.hpp>

#include "visatec/features/scene_tensor.hpp"

namespace visatec::features::detail {

// Pixels of one row assembled together (table 2.2), one float lane each.
constexpr int kChunk = 16;

// Pixels analysed at once, one per lane of a vector of doubles (GCC vector
// extension: one AVX-512 register, two AVX2 registers).
constexpr int kPixelLanes = 8;
using PixelDoubles = double __attribute__((vector_size(8 * kPixelLanes)));
using PixelMask = long long __attribute__((vector_size(8 * kPixelLanes)));

void top_singular_values_lanes(const PixelDoubles m[36], PixelDoubles basis[18], int count,
                               double out[kPixelLanes][3]);

// Pixels waiting for their singular values, analysed kPixelLanes at a time.
struct PixelBatch {
  PixelDoubles m[36];
  PixelDoubles basis[18];
  int count = 0;
  PixelBatch() {
    for (int e = 0; e < 18; ++e) basis[e] = PixelDoubles{};
    for (int c = 0; c < 3; ++c) basis[c * 6 + c] = PixelDoubles{} + 1.0;
  }
  // Adds the pixel `offset` of an assembled block.
  void add(const float block[36][kChunk], int offset) {
    for (int e = 0; e < 36; ++e) m[e][count] = block[e][offset];
    ++count;
  }
  // Singular values of the pixels added, in order; empties the batch.
  void run(double out[kPixelLanes][3]) {
    top_singular_values_lanes(m, basis, count, out);
    count = 0;
  }
};

// refine_lines on the tensor's three CV_32F planes (a, b, c).
bool refine_lines_on_planes(const std::array<cv::Mat, 3>& planes, const CompactSceneTensor& tensor,
                            const SceneTensorWindow& window, cv::Point2d offset, int iterations,
                            std::array<SceneTensorLine, 2>& lines, cv::Point2d& crossing);

}  // namespace visatec::features::detail
