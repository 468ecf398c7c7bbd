#pragma once
// Typed node parameters: the declaration (ParamSpec) and the resolved values a
// node reads in open() (Params).
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace visatec {

enum class ParamType { Bool, Int, Float, String, FloatList };

const char* to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

ParamType param_type_of(const ParamValue& value);
// Human-readable form, as YAML would write it: true, 3, 2.5, "text", [1, 2].
std::string format_param(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Float;
  std::optional<ParamValue> default_value;  // none: the graph must set it
  std::optional<double> minimum;            // numeric (and list element) bounds, inclusive
  std::optional<double> maximum;
  // The allowed values (an enumeration): strings for a string parameter,
  // integers for an int parameter (`ksize` in {1, 3, 5, 7}).
  std::vector<ParamValue> choices;
  std::optional<std::size_t> length;  // FloatList: the exact element count (6 for a pose)
  bool path = false;                  // String: a file or folder, relative to the graph file
  // Path: the file or folder must exist (checked from the contract alone, so
  // `validate` needs no code of the node type); an empty value is not checked.
  bool existing_path = false;
  // String: a file the node writes. When set it must not be a folder and, when
  // `extensions` are given, must end in one of them.
  bool output_file = false;
  std::vector<std::string> extensions;
  // Int: the bounds of the options field's C++ type when narrower than 64 bits.
  std::optional<std::pair<std::int64_t, std::int64_t>> int_limits;
  std::string doc;
  bool required() const { return !default_value.has_value(); }
  // Empty when `value` satisfies type, range, choices and the field's type, else why not.
  std::string check(const ParamValue& value) const;
};

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, ParamValue, std::less<>> values) : values_(std::move(values)) {}

  bool has(std::string_view name) const { return values_.find(name) != values_.end(); }
  const ParamValue& value(std::string_view name) const;

  bool get_bool(std::string_view name) const { return get<bool>(name); }
  std::int64_t get_int(std::string_view name) const { return get<std::int64_t>(name); }
  // Ints widen to float, so `sigma: 2` is a valid float parameter.
  double get_float(std::string_view name) const;
  const std::string& get_string(std::string_view name) const { return get<std::string>(name); }
  const std::vector<double>& get_float_list(std::string_view name) const {
    return get<std::vector<double>>(name);
  }
  void set(std::string name, ParamValue value) { values_[std::move(name)] = std::move(value); }
  const std::map<std::string, ParamValue, std::less<>>& all() const { return values_; }

 private:
  template <class T>
  const T& get(std::string_view name) const {
    const auto& v = value(name);
    if (auto* p = std::get_if<T>(&v)) return *p;
    throw ParamError("parameter '" + std::string(name) + "' is a " + to_string(param_type_of(v)));
  }
  std::map<std::string, ParamValue, std::less<>> values_;
};

}  // namespace visatec
