#include "graph_substitution.hpp"

#include "names.hpp"
#include "numbers.hpp"

namespace visatec::detail {

std::optional<ParamValue> infer_value(const YAML::Node& n, std::string* why) {
  auto fail = [&](std::string reason) -> std::optional<ParamValue> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (is_text_scalar(n)) return ParamValue(s);
    if (is_true(s)) return ParamValue(true);
    if (is_false(s)) return ParamValue(false);
    if (looks_like_int(s)) {
      if (auto i = parse_int(s)) return ParamValue(*i);
      return fail("the whole number " + s + " does not fit 64 bits");
    }
    if (looks_like_float(s)) {
      if (auto d = parse_float(s)) return ParamValue(*d);
      return fail("the number " + s + " is out of range");
    }
    return ParamValue(s);
  }
  if (n.IsSequence()) {
    std::vector<double> values;
    for (const auto& item : n) {
      if (!item.IsScalar() || !looks_like_float(item.Scalar()))
        return fail("a list may hold only numbers, not " + (item.IsScalar() ? "'" + item.Scalar() + "'"
                                                                              : std::string(yaml_kind(item))));
      auto d = parse_float(item.Scalar());
      if (!d) return fail("the number " + item.Scalar() + " is out of range");
      values.push_back(*d);
    }
    return ParamValue(std::move(values));
  }
  return fail(std::string("must be a scalar or a list of numbers, not ") + yaml_kind(n));
}

bool split_override(const std::string& text, std::string& name, std::string& value) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  name = text.substr(0, eq);
  value = text.substr(eq + 1);
  return true;
}

YAML::Node override_node(const std::string& value) {
  YAML::Node n;
  try {
    n = YAML::Load(value);
  } catch (const YAML::Exception&) {
    n = YAML::Node(value);
  }
  if (n.IsNull()) n = YAML::Node(std::string());
  return n;
}

void GraphParameters::read(const YAML::Node& params, const YAML::Node& key, const Report& report) {
  if (!params) return;
  if (!params.IsMap()) {
    report({doc_.value_location(key, params),
            std::string("'params' must be a map of name: value, not ") + yaml_kind(params), {}});
    return;
  }
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (!is_identifier(name)) {
      report({doc_.where(it->first), "graph parameter name " + quote(name) + " must be an identifier (letters, digits, _)", {}});
      continue;
    }
    if (values_.count(name)) {
      report({doc_.where(it->first), "graph parameter " + quote(name) + " is defined twice", {}});
      continue;
    }
    std::string why;
    auto value = infer_value(it->second, &why);
    if (!value) {
      report({doc_.value_location(it->first, it->second), "graph parameter " + quote(name) + ": " + why, {}});
      continue;
    }
    values_[name] = *value;
  }
}

void GraphParameters::apply_overrides(const std::vector<std::string>& overrides, const SourceLocation& at,
                                      const Report& report) {
  std::vector<std::string> names;
  for (const auto& [n, v] : values_) names.push_back(n);
  for (const auto& text : overrides) {
    std::string name, value;
    if (!split_override(text, name, value)) {
      report({at, "--set " + quote(text) + ": expected NAME=VALUE or NODE.PARAM=VALUE", {}});
      continue;
    }
    if (name.find('.') != std::string::npos) continue;  // a node parameter, applied later
    std::optional<ParamValue> parsed;
    try {
      YAML::Node n = YAML::Load(value);
      parsed = n.IsNull() ? ParamValue(std::string()) : infer_value(n);
    } catch (const YAML::Exception&) {
      parsed = ParamValue(value);
    }
    if (!values_.count(name)) {
      report({at, "--set " + quote(name) + ": the graph has no parameter " + quote(name) + suggestion(name, names) +
                      " (graph parameters: " + list_names(names) + ")", {}});
      continue;
    }
    if (!parsed) {
      report({at, "--set " + quote(name) + ": cannot read value " + quote(value), {}});
      continue;
    }
    values_[name] = *parsed;
  }
}

std::optional<ParamValue> GraphParameters::substitute(const YAML::Node& scalar, bool& substituted,
                                                      const Report& report) const {
  substituted = false;
  const std::string text = scalar.Scalar();
  if (text.find("${") == std::string::npos) return std::nullopt;
  // The references "${name}" in order; a "${" without its "}" is left as text.
  struct Reference {
    std::size_t start, length;
    std::string name;
  };
  std::vector<Reference> references;
  for (std::size_t at = text.find("${"); at != std::string::npos; at = text.find("${", at)) {
    const std::size_t close = text.find('}', at + 2);
    if (close == std::string::npos) break;
    references.push_back({at, close + 1 - at, text.substr(at + 2, close - at - 2)});
    at = close + 1;
  }
  if (references.empty()) return std::nullopt;
  substituted = true;
  if (references.size() == 1 && references[0].start == 0 && references[0].length == text.size()) {
    auto it = values_.find(references[0].name);
    if (it == values_.end()) {
      unresolved(scalar, references[0].name, report);
      return std::nullopt;
    }
    return it->second;
  }
  std::string out;
  std::size_t begin = 0;
  bool ok = true;
  for (const auto& r : references) {
    out.append(text, begin, r.start - begin);
    auto it = values_.find(r.name);
    if (it == values_.end()) {
      unresolved(scalar, r.name, report);
      ok = false;
    } else {
      const auto& v = it->second;
      out += std::holds_alternative<std::string>(v) ? std::get<std::string>(v) : format_param(v);
    }
    begin = r.start + r.length;
  }
  out.append(text, begin, std::string::npos);
  if (!ok) return std::nullopt;
  return ParamValue(out);
}

void GraphParameters::unresolved(const YAML::Node& at, const std::string& name, const Report& report) const {
  std::vector<std::string> names;
  for (const auto& [n, v] : values_) names.push_back(n);
  report({doc_.where(at),
          "unresolved ${" + name + "}: the graph has no parameter " + quote(name) + suggestion(name, names) +
              (names.empty() ? " (declare it under 'params:')" : " (graph parameters: " + list_names(names) + ")"),
          {}});
}

std::optional<ParamInput> GraphParameters::node_param(const YAML::Node& n, const SourceLocation& at,
                                                      const ParamSpec* declared, const Report& report) const {
  if (!declared) return ParamInput(doc_.to_literal(n, at));
  bool substituted = false;
  if (declared->type == ParamType::FloatList) {
    if (n.IsScalar()) {
      auto v = substitute(n, substituted, report);
      if (substituted) return v ? std::optional<ParamInput>(*v) : std::nullopt;
      return ParamInput(doc_.to_literal(n, at));
    }
    if (!n.IsSequence()) return ParamInput(doc_.to_literal(n, at));
    // Elements that substitute become the number they stand for (anything
    // else is refused by the builder as the element it is).
    std::vector<Literal> items;
    for (const auto& item : n) {
      std::optional<ParamValue> v = item.IsScalar() ? substitute(item, substituted, report) : std::nullopt;
      if (!substituted) {
        items.push_back(doc_.to_literal(item, doc_.where(item)));
        continue;
      }
      if (!v) return std::nullopt;
      std::string text = format_param(*v);
      if (auto* d = std::get_if<double>(&*v)) text = format_double(*d);
      items.push_back(Literal::scalar(std::move(text), doc_.where(item)));
    }
    return ParamInput(Literal::list(std::move(items), at));
  }
  if (!n.IsScalar()) return ParamInput(doc_.to_literal(n, at));
  auto sub = substitute(n, substituted, report);
  if (!substituted) return ParamInput(doc_.to_literal(n, at));
  if (!sub) return std::nullopt;
  // A string from substitution is read as the declared type.
  if (auto* s = std::get_if<std::string>(&*sub); s && declared->type != ParamType::String) {
    try {
      if (auto inferred = infer_value(YAML::Load(*s))) sub = *inferred;
    } catch (const YAML::Exception&) {
      // Not YAML ("[1," say): it stays a string and the builder names the mismatch.
    }
  }
  if (declared->type == ParamType::String && !std::holds_alternative<std::string>(*sub))
    return ParamInput(ParamValue(format_param(*sub)));  // e.g. a numeric graph parameter used as text
  return ParamInput(*sub);
}

}  // namespace visatec::detail
