#include "visatec/engine/literal.hpp"

#include "names.hpp"
#include "numbers.hpp"

namespace visatec {

Literal Literal::scalar(std::string text, std::optional<SourceLocation> where) {
  Literal l;
  l.kind_ = Kind::Scalar;
  l.text_ = std::move(text);
  l.where_ = std::move(where);
  return l;
}

Literal Literal::list(std::vector<Literal> items, std::optional<SourceLocation> where) {
  Literal l;
  l.kind_ = Kind::List;
  l.items_ = std::move(items);
  l.where_ = std::move(where);
  return l;
}

Literal Literal::map(std::vector<Entry> entries, std::optional<SourceLocation> where) {
  Literal l;
  l.kind_ = Kind::Map;
  l.entries_ = std::move(entries);
  l.where_ = std::move(where);
  return l;
}

Literal Literal::null(std::optional<SourceLocation> where) {
  Literal l;
  l.where_ = std::move(where);
  return l;
}

const char* Literal::kind_name() const {
  switch (kind_) {
    case Kind::Null: return "nothing";
    case Kind::Scalar: return "a scalar";
    case Kind::List: return "a list";
    case Kind::Map: return "a map";
  }
  return "?";
}

void Literal::refuse(const std::string& expected) const {
  throw LiteralError("expected " + expected + ", got " + (is_scalar() ? detail::quote(text_) : std::string(kind_name())));
}

const std::string& Literal::as_string() const {
  if (!is_scalar()) refuse("a scalar");
  return text_;
}

bool Literal::as_bool() const {
  if (is_scalar() && detail::is_true(text_)) return true;
  if (is_scalar() && detail::is_false(text_)) return false;
  refuse("true or false");
}

std::int64_t Literal::as_int() const {
  if (is_scalar())
    if (auto i = detail::parse_int(text_)) return *i;
  refuse(is_scalar() && detail::looks_like_int(text_) ? "a whole number that fits 64 bits" : "a whole number");
}

double Literal::as_double() const {
  if (is_scalar())
    if (auto d = detail::parse_float(text_)) return *d;
  refuse(is_scalar() && detail::looks_like_float(text_) ? "a number that fits a double" : "a number");
}

const std::vector<Literal>& Literal::as_list() const {
  if (!is_list()) refuse("a list");
  return items_;
}

std::vector<double> Literal::as_doubles(std::size_t count) const {
  const auto& items = as_list();
  if (count > 0 && items.size() != count)
    throw LiteralError("expected " + std::to_string(count) + " numbers, got " + std::to_string(items.size()));
  std::vector<double> values;
  values.reserve(items.size());
  for (const auto& item : items) values.push_back(item.as_double());
  return values;
}

const std::vector<Literal::Entry>& Literal::as_map() const {
  if (!is_map()) refuse("a map");
  return entries_;
}

const Literal* Literal::find(std::string_view key) const {
  if (!is_map()) return nullptr;
  for (const auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}

const Literal& Literal::at(std::string_view key) const {
  as_map();
  if (const Literal* v = find(key)) return *v;
  throw LiteralError("expected a map with '" + std::string(key) + "'");
}

}  // namespace visatec
