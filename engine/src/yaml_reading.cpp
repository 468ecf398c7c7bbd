#include "yaml_reading.hpp"

#include <map>

#include "names.hpp"

namespace visatec::detail {

const char* yaml_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

bool is_text_scalar(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

YAML::Node key_node(const YAML::Node& map, const std::string& name) {
  if (map.IsMap())
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == name) return it->first;
  return map;
}

// yaml-cpp counts lines at \n (a lone \r is no break for it) and columns in
// bytes; diagnostics count characters, as editors and GCC do.
YamlDocument::YamlDocument(std::string file, const std::string& text) : file_(std::move(file)), text_(&text) {
  line_starts_.assign(1, 0);
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(i + 1);
  // yaml-cpp drops a UTF-8 byte order mark before counting.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) line_starts_[0] = 3;
}

std::optional<YAML::Node> YamlDocument::parse(Diagnostic& error) const {
  try {
    return YAML::Load(*text_);
  } catch (const YAML::ParserException& e) {
    error = Diagnostic{where(e.mark), "YAML syntax error: " + e.msg, {}};
  } catch (const YAML::Exception& e) {
    error = Diagnostic{where(e.mark), "YAML error: " + e.msg, {}};
  }
  return std::nullopt;
}

int YamlDocument::character_column(const YAML::Mark& m) const {
  if (m.line < 0 || std::size_t(m.line) >= line_starts_.size() || m.column < 0) return m.column + 1;
  const std::size_t start = line_starts_[std::size_t(m.line)];
  const std::size_t end = std::min(text_->size(), start + std::size_t(m.column));
  int characters = 0;
  for (std::size_t i = start; i < end; ++i)
    if ((static_cast<unsigned char>((*text_)[i]) & 0xC0) != 0x80) ++characters;  // not a continuation byte
  return characters + 1;
}

SourceLocation YamlDocument::where(const YAML::Mark& m) const {
  if (m.is_null()) return top();
  return SourceLocation{file_, m.line + 1, character_column(m)};
}

// yaml-cpp keeps both entries of a repeated key and `map[key]` finds only the
// first, so a second `nodes:` or `sigma:` would be silently ignored.
std::vector<Diagnostic> YamlDocument::duplicate_keys(const YAML::Node& map, const std::string& what) const {
  std::vector<Diagnostic> out;
  if (!map.IsMap()) return out;
  std::map<std::string, SourceLocation> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    auto [first, inserted] = seen.emplace(key, where(it->first));
    if (!inserted)
      out.push_back(Diagnostic{where(it->first), what + quote(key) + " is given twice",
                               {"first given at " + to_string(first->second)}});
  }
  return out;
}

Literal YamlDocument::to_literal(const YAML::Node& n, const SourceLocation& at) const {
  // Aliases can make a small text a huge (or endless) tree: bound both.
  std::size_t budget = 100000;
  return to_literal(n, at, 0, budget);
}

Literal YamlDocument::to_literal(const YAML::Node& n, const SourceLocation& at, int depth, std::size_t& budget) const {
  constexpr int kMaxDepth = 64;
  if (!n || n.IsNull() || depth > kMaxDepth || budget == 0) return Literal::null(at);
  --budget;
  if (n.IsScalar()) return Literal::scalar(n.Scalar(), at);
  if (n.IsSequence()) {
    std::vector<Literal> items;
    for (const auto& item : n) items.push_back(to_literal(item, where(item), depth + 1, budget));
    return Literal::list(std::move(items), at);
  }
  if (n.IsMap()) {
    std::vector<Literal::Entry> entries;
    for (auto it = n.begin(); it != n.end(); ++it)
      entries.emplace_back(it->first.IsScalar() ? it->first.Scalar() : std::string(),
                           to_literal(it->second, value_location(it->first, it->second), depth + 1, budget));
    return Literal::map(std::move(entries), at);
  }
  return Literal::null(at);
}

}  // namespace visatec::detail
