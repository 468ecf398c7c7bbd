// The contracts of the feature nodes: typed ports, options structs, and one
// parameter name for one meaning across all of them.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "visatec/engine/registry.hpp"
#include "visatec/features/features_nodes.hpp"

using namespace visatec;

namespace {
std::vector<const NodeSpec*> feature_nodes(const Registry& registry) {
  std::vector<const NodeSpec*> nodes;
  for (const NodeSpec* spec : registry.nodes())
    if (spec->type().rfind("features.", 0) == 0 || spec->type().rfind("keypoints.", 0) == 0) nodes.push_back(spec);
  return nodes;
}
}  // namespace

TEST_CASE("every feature node declares typed ports and an options struct with documented parameters") {
  Registry registry;
  register_features_nodes(registry);
  const auto nodes = feature_nodes(registry);
  CHECK(nodes.size() == 9);
  for (const NodeSpec* spec : nodes) {
    INFO(spec->type());
    CHECK(spec->options_binding() != nullptr);
    for (const auto& port : spec->inputs()) CHECK(port.key != nullptr);
    for (const auto& port : spec->outputs()) CHECK(port.key != nullptr);
    for (const auto& param : spec->params()) {
      INFO(param.name);
      CHECK_FALSE(param.doc.empty());
    }
  }
}

TEST_CASE("feature nodes name a shared meaning alike") {
  Registry registry;
  register_features_nodes(registry);
  const auto has = [&](const std::string& type, const std::string& param) {
    const NodeSpec* spec = registry.find_node(type);
    return spec && spec->find_param(param) != nullptr;
  };
  for (const char* type : {"features.Harris", "features.OrientationTensor", "features.SceneTensor2D"}) {
    INFO(type);
    CHECK(has(type, "derivative_sigma"));
    CHECK(has(type, "integration_sigma"));
  }
  CHECK(has("features.LogPolarPatch", "derivative_sigma"));
  for (const char* type : {"features.Harris", "features.StructureMultivector", "features.SceneTensor2D"}) {
    INFO(type);
    CHECK(has(type, "threshold"));
    CHECK(has(type, "max_keypoints"));
  }
  for (const char* type : {"features.Harris", "features.StructureMultivector"}) {
    INFO(type);
    CHECK(has(type, "subpixel"));
    CHECK(has(type, "nms_radius"));
  }
}
