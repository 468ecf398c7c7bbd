#pragma once
// An exact k-nearest-neighbour index of points in a few dimensions (Euclidean),
// for matching tensor doublets to prototypes (seed 4.2.2, the KNN of fig. 4.7).
//
// Why a hand-made tree and not cv::flann: the doublet space has six dimensions
// (two opening angles and two directions on the unit circle) and tens of
// thousands of prototypes, where an exact k-d tree answers a query in a few
// microseconds; FLANN's fast indexes are approximate and randomised, so a
// loaded database could give other matches than the saved one. This tree is
// exact and built deterministically (median split on the widest axis), so
// equal points give equal answers.
#include <cstddef>
#include <utility>
#include <vector>

namespace visatec::pose {

class KdTree {
 public:
  KdTree() = default;
  // points: `count` rows of `dimensions` values, row-major; copied.
  KdTree(std::vector<float> points, int dimensions, std::size_t leaf_size = 8);

  std::size_t size() const { return dimensions_ ? points_.size() / std::size_t(dimensions_) : 0; }
  int dimensions() const { return dimensions_; }

  // The up to k points within max_distance of `query`, nearest first: (row,
  // squared distance). Ties are broken by the lower row.
  void nearest(const float* query, std::size_t k, float max_distance,
               std::vector<std::pair<std::size_t, float>>& out) const;

 private:
  struct Node {
    int axis = -1;           // -1: leaf
    float split = 0.0f;
    std::size_t begin = 0, end = 0;  // rows of order_ (leaves)
    std::size_t left = 0, right = 0;
  };
  std::size_t build(std::size_t begin, std::size_t end);
  float distance2(std::size_t row, const float* query) const;

  std::vector<float> points_;
  int dimensions_ = 0;
  std::size_t leaf_size_ = 8;
  std::vector<std::size_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace visatec::pose
