#include "visatec/knowledge/estimator_catalog.hpp"

#include <algorithm>

#include "visatec/knowledge/knowledge_error.hpp"
#include "visatec/knowledge/nearest_view_estimator.hpp"

namespace visatec::knowledge {

EstimatorCatalog& EstimatorCatalog::add(std::string name, Factory factory) {
  if (contains(name)) throw KnowledgeError("estimator catalog: '" + name + "' is added twice");
  entries_.emplace_back(std::move(name), std::move(factory));
  return *this;
}

bool EstimatorCatalog::contains(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == name; });
}

std::vector<std::string> EstimatorCatalog::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.first);
  return out;
}

std::unique_ptr<TrainableEstimator> EstimatorCatalog::make(const std::string& name, const std::string& object) const {
  for (const auto& e : entries_)
    if (e.first == name) return e.second(object);
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.first;
  throw KnowledgeError("unknown trainable estimator '" + name + "' (known: " + known + ")");
}

EstimatorCatalog reference_estimators() {
  EstimatorCatalog catalog;
  catalog.add(NearestViewEstimator::kName,
              [](const std::string& object) { return std::make_unique<NearestViewEstimator>(object); });
  return catalog;
}

}  // namespace visatec::knowledge
