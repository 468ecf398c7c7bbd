#include "visatec/servo/semi_random_search.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace visatec::servo {

SemiRandomSearch::SemiRandomSearch(SearchArea area, int cells_x, int cells_y, std::uint64_t seed)
    : area_(area), cells_x_(cells_x), cells_y_(cells_y), random_(seed) {
  if (cells_x < 1 || cells_y < 1) throw std::invalid_argument("the search needs at least one cell each way");
  if (area.x_max <= area.x_min || area.y_max <= area.y_min)
    throw std::invalid_argument("the search area is empty");
  reshuffle();
}

void SemiRandomSearch::reshuffle() {
  order_.resize(std::size_t(cells_x_ * cells_y_));
  std::iota(order_.begin(), order_.end(), 0);
  std::shuffle(order_.begin(), order_.end(), random_);
  next_ = 0;
}

Eigen::Vector2d SemiRandomSearch::next() {
  if (next_ >= order_.size()) reshuffle();
  const int cell = order_[next_++];
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double cell_width = (area_.x_max - area_.x_min) / cells_x_;
  const double cell_height = (area_.y_max - area_.y_min) / cells_y_;
  return {area_.x_min + (cell % cells_x_ + unit(random_)) * cell_width,
          area_.y_min + (cell / cells_x_ + unit(random_)) * cell_height};
}

}  // namespace visatec::servo
