#pragma once
// Literal: a value as a graph file writes it, before anything knows its type:
// nothing, a scalar (its text), a list or a map, with where it was written.
// Front ends (the YAML loader) produce literals; value types read their
// literal form (a feedback seed) with the helpers below, and the graph builder
// reads parameters from them by their declared type.
//
//   Value command_from_literal(const Literal& l) {
//     if (l.is_scalar() && l.as_string() == "hold") return Value::make(RobotCommand::hold());
//     if (const Literal* to = l.find("move_to")) return Value::make(RobotCommand::move_to(pose(*to)));
//     throw LiteralError("a robot command is 'hold' or {move_to: [...]}");
//   }
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "visatec/engine/diagnostics.hpp"

namespace visatec {

// A literal that is not what its reader expected; the message says what was
// expected and what was found ("expected a number, got 'wide'").
class LiteralError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Literal {
 public:
  enum class Kind { Null, Scalar, List, Map };
  using Entry = std::pair<std::string, Literal>;

  Literal() = default;  // nothing (YAML's `~` or an empty value)
  static Literal scalar(std::string text, std::optional<SourceLocation> where = std::nullopt);
  static Literal list(std::vector<Literal> items, std::optional<SourceLocation> where = std::nullopt);
  static Literal map(std::vector<Entry> entries, std::optional<SourceLocation> where = std::nullopt);
  static Literal null(std::optional<SourceLocation> where = std::nullopt);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_list() const { return kind_ == Kind::List; }
  bool is_map() const { return kind_ == Kind::Map; }
  // "nothing", "a scalar", "a list" or "a map", for messages.
  const char* kind_name() const;

  // Where the literal was written; empty for literals made in code.
  const std::optional<SourceLocation>& where() const { return where_; }
  Literal& set_where(SourceLocation where) {
    where_ = std::move(where);
    return *this;
  }

  // Scalars. Numbers are decimal (010 is 10) and must fit: as_int() refuses
  // 2.5 and 20-digit numbers, as_double() refuses 1e999. Bools are true/false
  // (also True, TRUE, False, FALSE). All throw LiteralError otherwise.
  const std::string& as_string() const;
  bool as_bool() const;
  std::int64_t as_int() const;
  double as_double() const;

  // Lists: the items, or the numbers of a list of numbers (`count` > 0: exactly
  // that many).
  const std::vector<Literal>& as_list() const;
  std::vector<double> as_doubles(std::size_t count = 0) const;

  // Maps: the entries in written order; find() is null when the key is absent
  // or this is not a map, at() throws.
  const std::vector<Entry>& as_map() const;
  const Literal* find(std::string_view key) const;
  const Literal& at(std::string_view key) const;

 private:
  [[noreturn]] void refuse(const std::string& expected) const;
  Kind kind_ = Kind::Null;
  std::string text_;
  std::vector<Literal> items_;
  std::vector<Entry> entries_;
  std::optional<SourceLocation> where_;
};

}  // namespace visatec
