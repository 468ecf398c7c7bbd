#pragma once
// Parameters bound to the fields of a node's options struct. The default is the
// field's initialiser; the name, doc, range and choices are written once, next
// to the field, in a `describe` function the engine reads:
//
//   struct BlurOptions {
//     double sigma = 1.5;
//     int border = 4;
//     template <class Schema>
//     static void describe(Schema& s) {
//       s.field("sigma", &BlurOptions::sigma, "standard deviation, pixels").range(0.1, 50);
//       s.field("border", &BlurOptions::border, "cv::BorderTypes").choices({0, 1, 2, 4});
//       s.rule("border", [](const BlurOptions& o) { return o.sigma > 10 && o.border == 0 ? "..." : ""; });
//     }
//   };
//
// `describe` is a template, so an algorithm's options struct needs no engine
// header. NodeSpec::options<BlurOptions>() turns the fields into the contract's
// parameters; OpenContext::options<BlurOptions>() hands the node the filled
// struct. Rules and static checks (a file that must exist) run when the graph
// is checked, so `visatec validate` reports them at the parameter's line.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "visatec/engine/params.hpp"

namespace visatec {

// What a static check of a node's options found. Problems name the parameter
// they are about, so the loader reports them at that parameter's line.
class OptionsCheck {
 public:
  struct Problem {
    std::string param;  // empty: the node as a whole
    std::string message;
  };
  explicit OptionsCheck(std::filesystem::path graph_dir) : graph_dir_(std::move(graph_dir)) {}
  void error(std::string param, std::string message) { problems_.push_back({std::move(param), std::move(message)}); }
  void node_error(std::string message) { problems_.push_back({{}, std::move(message)}); }
  // Relative paths in parameters are relative to the graph file's folder.
  const std::filesystem::path& graph_dir() const { return graph_dir_; }
  const std::vector<Problem>& problems() const { return problems_; }
  bool ok() const { return problems_.empty(); }

 private:
  std::filesystem::path graph_dir_;
  std::vector<Problem> problems_;
};

// The type-erased side of an options schema, kept in a NodeSpec.
class OptionsBinding {
 public:
  virtual ~OptionsBinding() = default;
  // A filled options struct from checked parameter values; path fields are
  // resolved against `graph_dir`. Throws ParamError naming the parameter.
  virtual std::shared_ptr<const void> bind(const Params& params, const std::filesystem::path& graph_dir) const = 0;
  // Cross-parameter rules, then the static check.
  virtual void check(const void* options, OptionsCheck& check) const = 0;
  virtual const std::type_info& type() const = 0;
  // Whether there are rules or static checks: code that must run to check the
  // options (the module is loaded for it); without, the contract says it all.
  virtual bool has_checks() const { return true; }
};

namespace detail {
template <class T>
struct is_std_array : std::false_type {};
template <std::size_t N>
struct is_std_array<std::array<double, N>> : std::true_type {};

std::filesystem::path resolve_against(const std::filesystem::path& directory, const std::string& path);
[[noreturn]] void throw_param_error(const std::string& name, const std::string& why);
}  // namespace detail

template <class Options>
class OptionsSchema {
 public:
  using Setter = std::function<void(Options&, const ParamValue&, const std::filesystem::path&)>;

  // Refines the parameter a field() call declared.
  class Field {
   public:
    Field(OptionsSchema& schema, std::size_t index) : schema_(&schema), index_(index) {}
    Field& range(double minimum, double maximum) {
      spec().minimum = minimum;
      spec().maximum = maximum;
      return *this;
    }
    Field& minimum(double value) {
      spec().minimum = value;
      return *this;
    }
    Field& maximum(double value) {
      spec().maximum = value;
      return *this;
    }
    Field& choices(std::initializer_list<const char*> allowed) {
      spec().choices.clear();
      for (const char* c : allowed) spec().choices.emplace_back(std::string(c));
      return *this;
    }
    Field& choices(std::initializer_list<int> allowed) {
      spec().choices.clear();
      for (int c : allowed) spec().choices.emplace_back(std::int64_t(c));
      return *this;
    }
    // No default: the graph must set it.
    Field& required() {
      spec().default_value.reset();
      return *this;
    }
    // A path that must exist when set. Declared rather than checked in code, it
    // is part of the contract, so `validate` checks it without loading the
    // node type's module.
    Field& existing_path() {
      if (spec().type != ParamType::String) throw std::logic_error("existing_path() on a field that is not a path");
      spec().path = true;
      spec().existing_path = true;
      return *this;
    }

    // A file the node writes (a folder is refused; with extensions, the file
    // must end in one of them), declared like existing_path().
    Field& output_file(std::initializer_list<const char*> extensions = {}) {
      if (spec().type != ParamType::String) throw std::logic_error("output_file() on a field that is not a path");
      spec().path = true;
      spec().output_file = true;
      spec().extensions.assign(extensions.begin(), extensions.end());
      return *this;
    }

   private:
    ParamSpec& spec() { return schema_->params_[index_]; }
    OptionsSchema* schema_;
    std::size_t index_;
  };

  template <class F>
  Field field(std::string name, F Options::*member, std::string doc) {
    const Options defaults{};
    ParamSpec spec;
    spec.name = name;
    spec.doc = std::move(doc);
    Setter set;
    if constexpr (std::is_same_v<F, bool>) {
      spec.type = ParamType::Bool;
      spec.default_value = ParamValue(defaults.*member);
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path&) { o.*member = std::get<bool>(v); };
    } else if constexpr (std::is_integral_v<F>) {
      spec.type = ParamType::Int;
      spec.default_value = ParamValue(std::int64_t(defaults.*member));
      constexpr auto low = std::numeric_limits<F>::min();
      constexpr auto high = std::numeric_limits<F>::max();
      if constexpr (std::is_signed_v<F> ? sizeof(F) < sizeof(std::int64_t) : true)
        spec.int_limits = {std::int64_t(low), std::uint64_t(high) > std::uint64_t(std::numeric_limits<std::int64_t>::max())
                                                  ? std::numeric_limits<std::int64_t>::max()
                                                  : std::int64_t(high)};
      set = [member, name](Options& o, const ParamValue& v, const std::filesystem::path&) {
        const std::int64_t i = std::get<std::int64_t>(v);
        // A negative value is compared as signed: cast to unsigned it would look huge.
        if (i < std::int64_t(std::numeric_limits<F>::min()) ||
            (i >= 0 && std::uint64_t(i) > std::uint64_t(std::numeric_limits<F>::max())))
          detail::throw_param_error(name, "= " + std::to_string(i) + " does not fit its field");
        o.*member = F(i);
      };
    } else if constexpr (std::is_floating_point_v<F>) {
      spec.type = ParamType::Float;
      spec.default_value = ParamValue(double(defaults.*member));
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path&) {
        o.*member = F(std::holds_alternative<std::int64_t>(v) ? double(std::get<std::int64_t>(v)) : std::get<double>(v));
      };
    } else if constexpr (std::is_same_v<F, std::string>) {
      spec.type = ParamType::String;
      spec.default_value = ParamValue(defaults.*member);
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path&) {
        o.*member = std::get<std::string>(v);
      };
    } else if constexpr (std::is_same_v<F, std::filesystem::path>) {
      // A path: relative to the graph file's folder; empty stays empty.
      spec.type = ParamType::String;
      spec.path = true;
      spec.default_value = ParamValue((defaults.*member).string());
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path& directory) {
        o.*member = detail::resolve_against(directory, std::get<std::string>(v));
      };
    } else if constexpr (std::is_same_v<F, std::vector<double>>) {
      spec.type = ParamType::FloatList;
      spec.default_value = ParamValue(defaults.*member);
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path&) {
        o.*member = std::get<std::vector<double>>(v);
      };
    } else if constexpr (detail::is_std_array<F>::value) {
      spec.type = ParamType::FloatList;
      spec.length = std::tuple_size_v<F>;
      const auto& d = defaults.*member;
      spec.default_value = ParamValue(std::vector<double>(d.begin(), d.end()));
      set = [member](Options& o, const ParamValue& v, const std::filesystem::path&) {
        const auto& list = std::get<std::vector<double>>(v);
        for (std::size_t i = 0; i < std::tuple_size_v<F>; ++i) (o.*member)[i] = list[i];
      };
    } else {
      static_assert(sizeof(F) == 0, "option fields are bool, integers, floats, std::string, std::filesystem::path, "
                                    "std::vector<double>, std::array<double, N> or enums with names");
    }
    return add(std::move(spec), std::move(set));
  }

  // An enumeration written by name in the graph: {{"grey", Mode::Grey}, ...}.
  template <class E>
    requires std::is_enum_v<E>
  Field field(std::string name, E Options::*member, std::string doc,
              std::initializer_list<std::pair<const char*, E>> names) {
    const Options defaults{};
    std::vector<std::pair<std::string, E>> table;
    for (const auto& [text, value] : names) table.emplace_back(text, value);
    ParamSpec spec;
    spec.name = name;
    spec.doc = std::move(doc);
    spec.type = ParamType::String;
    for (const auto& [text, value] : table) {
      spec.choices.emplace_back(text);
      if (value == defaults.*member) spec.default_value = ParamValue(text);
    }
    Setter set = [member, table, name](Options& o, const ParamValue& v, const std::filesystem::path&) {
      const auto& text = std::get<std::string>(v);
      for (const auto& [t, value] : table)
        if (t == text) {
          o.*member = value;
          return;
        }
      detail::throw_param_error(name, "= \"" + text + "\" names no value");
    };
    return add(std::move(spec), std::move(set));
  }

  // A rule over several fields: returns why the options are refused, or "" when
  // they are fine. The problem is reported at `param`'s line.
  OptionsSchema& rule(std::string param, std::function<std::string(const Options&)> rule) {
    rules_.push_back({std::move(param), std::move(rule)});
    return *this;
  }
  // A static check of what the options name (files, devices): everything open()
  // would refuse. It must not acquire anything.
  OptionsSchema& check(std::function<void(const Options&, OptionsCheck&)> check) {
    checks_.push_back(std::move(check));
    return *this;
  }

  const std::vector<ParamSpec>& params() const { return params_; }

  std::shared_ptr<const OptionsBinding> binding() const { return std::make_shared<const Binding>(*this); }

 private:
  Field add(ParamSpec spec, Setter set) {
    params_.push_back(std::move(spec));
    setters_.push_back(std::move(set));
    return Field(*this, params_.size() - 1);
  }

  struct Rule {
    std::string param;
    std::function<std::string(const Options&)> check;
  };

  class Binding final : public OptionsBinding {
   public:
    explicit Binding(const OptionsSchema& schema) : schema_(schema) {}
    std::shared_ptr<const void> bind(const Params& params, const std::filesystem::path& graph_dir) const override {
      auto options = std::make_shared<Options>();
      for (std::size_t i = 0; i < schema_.params_.size(); ++i) {
        const ParamSpec& p = schema_.params_[i];
        if (!params.has(p.name)) {
          if (p.required()) detail::throw_param_error(p.name, "is required");
          continue;
        }
        const ParamValue& v = params.value(p.name);
        if (std::string why = p.check(v); !why.empty()) throw ParamError(why);
        schema_.setters_[i](*options, v, graph_dir);
      }
      return options;
    }
    void check(const void* options, OptionsCheck& check) const override {
      const auto& o = *static_cast<const Options*>(options);
      for (const auto& r : schema_.rules_)
        if (std::string why = r.check(o); !why.empty()) check.error(r.param, std::move(why));
      for (const auto& c : schema_.checks_) c(o, check);
    }
    const std::type_info& type() const override { return typeid(Options); }
    bool has_checks() const override { return !schema_.rules_.empty() || !schema_.checks_.empty(); }

   private:
    OptionsSchema schema_;
  };

  std::vector<ParamSpec> params_;
  std::vector<Setter> setters_;
  std::vector<Rule> rules_;
  std::vector<std::function<void(const Options&, OptionsCheck&)>> checks_;
};

}  // namespace visatec
