#include "visatec/pose/kd_tree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace visatec::pose {

KdTree::KdTree(std::vector<float> points, int dimensions, std::size_t leaf_size)
    : points_(std::move(points)), dimensions_(dimensions), leaf_size_(std::max<std::size_t>(1, leaf_size)) {
  if (dimensions < 1 || points_.size() % std::size_t(dimensions) != 0)
    throw std::invalid_argument("KdTree: the point values are not a whole number of rows");
  order_.resize(size());
  std::iota(order_.begin(), order_.end(), std::size_t(0));
  if (!order_.empty()) build(0, order_.size());
}

std::size_t KdTree::build(std::size_t begin, std::size_t end) {
  const std::size_t index = nodes_.size();
  nodes_.push_back({});
  Node node;
  node.begin = begin;
  node.end = end;
  if (end - begin > leaf_size_) {
    // The widest axis of the points' bounding box.
    int axis = 0;
    float widest = -1.0f;
    for (int d = 0; d < dimensions_; ++d) {
      float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
      for (std::size_t i = begin; i < end; ++i) {
        const float v = points_[order_[i] * std::size_t(dimensions_) + std::size_t(d)];
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      if (hi - lo > widest) widest = hi - lo, axis = d;
    }
    if (widest > 0.0f) {
      const std::size_t middle = begin + (end - begin) / 2;
      auto value = [&](std::size_t row) { return points_[row * std::size_t(dimensions_) + std::size_t(axis)]; };
      std::nth_element(order_.begin() + std::ptrdiff_t(begin), order_.begin() + std::ptrdiff_t(middle),
                       order_.begin() + std::ptrdiff_t(end), [&](std::size_t a, std::size_t b) {
                         return value(a) < value(b) || (value(a) == value(b) && a < b);
                       });
      node.axis = axis;
      node.split = value(order_[middle]);
      node.left = build(begin, middle);
      node.right = build(middle, end);
    }
  }
  nodes_[index] = node;
  return index;
}

float KdTree::distance2(std::size_t row, const float* query) const {
  const float* p = &points_[row * std::size_t(dimensions_)];
  float sum = 0.0f;
  for (int d = 0; d < dimensions_; ++d) {
    const float diff = p[d] - query[d];
    sum += diff * diff;
  }
  return sum;
}

void KdTree::nearest(const float* query, std::size_t k, float max_distance,
                     std::vector<std::pair<std::size_t, float>>& out) const {
  out.clear();
  if (k == 0 || nodes_.empty()) return;
  float bound = max_distance * max_distance;
  auto better = [](const std::pair<std::size_t, float>& a, const std::pair<std::size_t, float>& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  };
  // out is kept as a max-heap of the best k by (distance, row).
  auto offer = [&](std::size_t row, float d2) {
    if (d2 > bound) return;
    const std::pair<std::size_t, float> candidate(row, d2);
    if (out.size() < k) {
      out.push_back(candidate);
      std::push_heap(out.begin(), out.end(), better);
    } else if (better(candidate, out.front())) {
      std::pop_heap(out.begin(), out.end(), better);
      out.back() = candidate;
      std::push_heap(out.begin(), out.end(), better);
    } else {
      return;
    }
    if (out.size() == k) bound = std::min(bound, out.front().second);
  };
  // Depth-first, nearer side first; a far side is visited when the splitting
  // plane is within the current bound.
  struct Pending {
    std::size_t node;
    float plane2;
  };
  Pending stack[128];
  int top = 0;
  stack[top++] = {0, 0.0f};
  while (top > 0) {
    const Pending p = stack[--top];
    if (p.plane2 > bound) continue;
    const Node& node = nodes_[p.node];
    if (node.axis < 0) {
      for (std::size_t i = node.begin; i < node.end; ++i) offer(order_[i], distance2(order_[i], query));
      continue;
    }
    const float diff = query[node.axis] - node.split;
    const std::size_t nearer = diff < 0 ? node.left : node.right, farther = diff < 0 ? node.right : node.left;
    if (top + 2 > 128) throw std::logic_error("KdTree: deeper than 64 levels");
    stack[top++] = {farther, diff * diff};
    stack[top++] = {nearer, 0.0f};
  }
  std::sort_heap(out.begin(), out.end(), better);
}

}  // namespace visatec::pose
