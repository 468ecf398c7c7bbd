#pragma once
// Reading the YAML text of a graph: parsing, positions as FILE:LINE:COL in
// characters (not bytes), the value-or-key location of empty values, repeated
// keys (which yaml-cpp keeps silently), and YAML values as engine literals.
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visatec/engine/diagnostics.hpp"
#include "visatec/engine/literal.hpp"

namespace visatec::detail {

// "a map", "a list", "a scalar", "nothing".
const char* yaml_kind(const YAML::Node& n);
// Quoted scalars and explicit !!str scalars are text, whatever they look like.
bool is_text_scalar(const YAML::Node& n);
// The key node of `name` in a map (for positions), or the map itself.
YAML::Node key_node(const YAML::Node& map, const std::string& name);

class YamlDocument {
 public:
  YamlDocument(std::string file, const std::string& text);

  // The parsed root, or nullopt with the syntax error in `error`.
  std::optional<YAML::Node> parse(Diagnostic& error) const;

  const std::string& file() const { return file_; }
  SourceLocation where(const YAML::Mark& m) const;
  SourceLocation where(const YAML::Node& n) const { return where(n.Mark()); }
  SourceLocation top() const { return SourceLocation{file_, 1, 1}; }
  // An empty value (`sigma:`) carries the mark of the next token, often on a
  // later line: point at its key instead.
  SourceLocation value_location(const YAML::Node& key, const YAML::Node& value) const {
    return !value || value.IsNull() ? where(key) : where(value);
  }
  // "WHAT 'key' is given twice" for each repeated key of a map.
  std::vector<Diagnostic> duplicate_keys(const YAML::Node& map, const std::string& what) const;
  // The value as a literal, located at `at` (nested values at their own
  // marks). Values nested deeper, or larger, than any graph needs (aliases
  // that refer to themselves) read as nothing there.
  Literal to_literal(const YAML::Node& n, const SourceLocation& at) const;

 private:
  Literal to_literal(const YAML::Node& n, const SourceLocation& at, int depth, std::size_t& budget) const;
  int character_column(const YAML::Mark& m) const;
  std::string file_;
  const std::string* text_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace visatec::detail
