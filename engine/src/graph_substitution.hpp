#pragma once
// Graph parameters (`params:`), their --set overrides and ${name}
// substitution in node parameters and plugin paths: a text-level step of the
// YAML front end, before the builder sees a value.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visatec/engine/literal.hpp"
#include "visatec/engine/params.hpp"
#include "yaml_reading.hpp"

namespace visatec::detail {

using Report = std::function<void(Diagnostic)>;

// A graph parameter or --set value typed by its YAML form (quoted scalars stay
// strings); nullopt with `why` when it is no parameter value.
std::optional<ParamValue> infer_value(const YAML::Node& n, std::string* why = nullptr);
// "NAME=VALUE" split at the first '='; false when there is none or no name.
bool split_override(const std::string& text, std::string& name, std::string& value);
// An override's VALUE as YAML (text that is not YAML stays a string; nothing is "").
YAML::Node override_node(const std::string& value);

// A node parameter as the builder takes it: the literal as written, or the
// typed value a ${name} stands for.
using ParamInput = std::variant<ParamValue, Literal>;

class GraphParameters {
 public:
  explicit GraphParameters(const YamlDocument& doc) : doc_(doc) {}

  // The `params:` section (`key` is its key, for an empty value's position).
  void read(const YAML::Node& params, const YAML::Node& key, const Report& report);
  // The NAME=VALUE overrides (NODE.PARAM ones are left for the nodes), reported at `at`.
  void apply_overrides(const std::vector<std::string>& overrides, const SourceLocation& at, const Report& report);
  const std::map<std::string, ParamValue>& values() const { return values_; }

  // ${name} in a scalar: nullopt with `substituted` false when it has none,
  // nullopt with `substituted` true when a name is unresolved (reported). A
  // scalar that is exactly "${name}" takes the parameter's own type; inside
  // longer text the value is formatted.
  std::optional<ParamValue> substitute(const YAML::Node& scalar, bool& substituted, const Report& report) const;
  // A node parameter's value for `declared` (null when the node type or the
  // parameter is unknown: left as written). Nullopt when a substitution failed.
  std::optional<ParamInput> node_param(const YAML::Node& value, const SourceLocation& at, const ParamSpec* declared,
                                       const Report& report) const;

 private:
  void unresolved(const YAML::Node& at, const std::string& name, const Report& report) const;
  const YamlDocument& doc_;
  std::map<std::string, ParamValue> values_;
};

}  // namespace visatec::detail
