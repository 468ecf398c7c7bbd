#include "visatec/engine/params.hpp"

#include <cmath>
#include <sstream>

namespace visatec {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Float: return "float";
    case ParamType::String: return "string";
    case ParamType::FloatList: return "float_list";
  }
  return "?";
}

ParamType param_type_of(const ParamValue& value) {
  switch (value.index()) {
    case 0: return ParamType::Bool;
    case 1: return ParamType::Int;
    case 2: return ParamType::Float;
    case 3: return ParamType::String;
    default: return ParamType::FloatList;
  }
}

namespace {
std::string format_number(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}
// An int choice matches an int or an integral float value.
bool same_choice(const ParamValue& choice, const ParamValue& value) {
  if (choice == value) return true;
  const auto* c = std::get_if<std::int64_t>(&choice);
  const auto* d = std::get_if<double>(&value);
  return c && d && double(*c) == *d;
}
}  // namespace

std::string format_param(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return format_number(v); }
    std::string operator()(const std::string& v) const { return "\"" + v + "\""; }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::check(const ParamValue& value) const {
  const ParamType got = param_type_of(value);
  const bool widened = type == ParamType::Float && got == ParamType::Int;
  if (got != type && !widened)
    return std::string("parameter '") + name + "' expects " + to_string(type) + ", got " + to_string(got) + " " +
           format_param(value);
  auto out_of_range = [&](double v) {
    return (minimum && v < *minimum) || (maximum && v > *maximum) || std::isnan(v);
  };
  auto range_text = [&] {
    std::string lo = minimum ? format_number(*minimum) : "-inf";
    std::string hi = maximum ? format_number(*maximum) : "inf";
    return "[" + lo + ", " + hi + "]";
  };
  if (got == ParamType::Int || got == ParamType::Float) {
    const double v = got == ParamType::Int ? double(std::get<std::int64_t>(value)) : std::get<double>(value);
    if (out_of_range(v))
      return "parameter '" + name + "' = " + format_param(value) + " is outside its range " + range_text();
    if (const auto* i = std::get_if<std::int64_t>(&value); i && int_limits && (*i < int_limits->first || *i > int_limits->second))
      return "parameter '" + name + "' = " + format_param(value) + " does not fit its field, [" +
             std::to_string(int_limits->first) + ", " + std::to_string(int_limits->second) + "]";
  }
  if (got == ParamType::FloatList) {
    const auto& list = std::get<std::vector<double>>(value);
    if (length && list.size() != *length)
      return "parameter '" + name + "' needs " + std::to_string(*length) + " numbers, got " +
             std::to_string(list.size());
    for (double v : std::get<std::vector<double>>(value))
      if (out_of_range(v))
        return "parameter '" + name + "' element " + format_number(v) + " is outside its range " + range_text();
  }
  if (!choices.empty()) {
    bool found = false;
    for (const auto& c : choices) found = found || same_choice(c, value);
    if (!found) {
      std::string list;
      for (const auto& c : choices) {
        const auto* text = std::get_if<std::string>(&c);
        list += (list.empty() ? "" : ", ") + (text ? *text : format_param(c));
      }
      return "parameter '" + name + "' = " + format_param(value) + " is not one of: " + list;
    }
  }
  return {};
}

const ParamValue& Params::value(std::string_view name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ParamError("no parameter '" + std::string(name) + "'");
  return it->second;
}

double Params::get_float(std::string_view name) const {
  const auto& v = value(name);
  if (auto* i = std::get_if<std::int64_t>(&v)) return double(*i);
  return get<double>(name);
}

}  // namespace visatec
