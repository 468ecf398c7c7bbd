#include "visatec/pose/location_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace visatec::pose {

std::vector<std::size_t> location_order(const std::vector<ObjectHypothesis>& hypotheses, double radius) {
  if (!(std::isfinite(radius) && radius >= 0))
    throw std::invalid_argument("rank_by_location: the radius must be a distance (pixels), not " + std::to_string(radius));
  std::vector<std::size_t> by_confidence(hypotheses.size());
  std::iota(by_confidence.begin(), by_confidence.end(), 0);
  std::stable_sort(by_confidence.begin(), by_confidence.end(), [&](std::size_t a, std::size_t b) {
    return hypotheses[a].confidence > hypotheses[b].confidence;
  });
  if (radius == 0) return by_confidence;
  std::vector<std::size_t> firsts, rest;
  for (std::size_t i : by_confidence) {
    const ObjectHypothesis& h = hypotheses[i];
    const bool near = std::any_of(firsts.begin(), firsts.end(), [&](std::size_t f) {
      const ObjectHypothesis& first = hypotheses[f];
      return std::hypot(h.u - first.u, h.v - first.v) < radius * first.scale;
    });
    (near ? rest : firsts).push_back(i);
  }
  firsts.insert(firsts.end(), rest.begin(), rest.end());
  return firsts;
}

void rank_by_location(ObjectHypotheses& hypotheses, double radius) {
  const std::vector<std::size_t> order = location_order(hypotheses.ranked, radius);
  std::vector<ObjectHypothesis> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back(std::move(hypotheses.ranked[i]));
  hypotheses.ranked = std::move(out);
}

double object_image_radius(const std::vector<std::vector<double>>& distances_per_view) {
  std::vector<double> reach;  // per view
  for (std::vector<double> view : distances_per_view) {
    if (view.empty()) continue;
    // The 95th percentile (nearest rank): a thin part (the socket's cable)
    // gives a few far points that would double the radius.
    std::sort(view.begin(), view.end());
    reach.push_back(view[std::size_t(std::ceil(0.95 * double(view.size()))) - 1]);
  }
  if (reach.empty()) return 0.0;
  std::sort(reach.begin(), reach.end());
  const std::size_t n = reach.size();
  return n % 2 ? reach[n / 2] : 0.5 * (reach[n / 2 - 1] + reach[n / 2]);
}

}  // namespace visatec::pose
