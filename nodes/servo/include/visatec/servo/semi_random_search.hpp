#pragma once
// Semi-random search positions in the reference plane (seed 6.1.3 state 1,
// 6.2.1). The seed gives no formula; we read "semi-random" as stratified
// random: the search area is cut into cells, visited in a shuffled order with
// a random position inside each, so that the whole area is seen within
// cells_x * cells_y moves, yet no pattern repeats. Deterministic for a seed.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace visatec::servo {

struct SearchArea {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // metres, world frame
};

class SemiRandomSearch {
 public:
  SemiRandomSearch(SearchArea area, int cells_x, int cells_y, std::uint64_t seed);
  Eigen::Vector2d next();

 private:
  void reshuffle();
  SearchArea area_;
  int cells_x_, cells_y_;
  std::mt19937_64 random_;
  std::vector<int> order_;
  std::size_t next_ = 0;
};

}  // namespace visatec::servo
