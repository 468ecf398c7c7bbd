#pragma once
// NodeSpec: the static contract of a node type (MediaPipe's calculator contract,
// Drake's declared ports): typed inputs and outputs, typed parameters with
// defaults, ranges and docs, and whether process() may run concurrently.
// The engine checks a whole graph against these contracts before anything runs.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "visatec/engine/options.hpp"
#include "visatec/engine/params.hpp"
#include "visatec/engine/ports.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

class Node;

struct PortSpec {
  std::string name;
  std::string type;  // a registered type name, or kAnyType
  std::string doc;
  bool optional = false;  // inputs only: the graph may leave it unconnected
  // The port's declaration (an Input<T> or Output<T> constant): how the node
  // finds it at run time. Null for ports added by name (dynamic contracts).
  const void* key = nullptr;
};

enum class NodeKind { Source, Transform, Sink };
const char* to_string(NodeKind kind);

class NodeSpec {
 public:
  using Factory = std::function<std::unique_ptr<Node>()>;

  NodeSpec() = default;
  NodeSpec(std::string type, std::string doc) : type_(std::move(type)), doc_(std::move(doc)) {}

  // Ports by name and type name, for contracts built at run time (a manifest,
  // a binding to another language); typed nodes use ports().
  NodeSpec& add_input(std::string name, std::string type, std::string doc, bool optional, const void* key = nullptr);
  NodeSpec& add_output(std::string name, std::string type, std::string doc, const void* key = nullptr);

  // The contract's ports from their typed declarations, in order (MediaPipe's
  // node contract): .ports(kImage, kMask, kResult).
  template <class... Ports>
  NodeSpec& ports(const Ports&... declarations) {
    (add_port(declarations), ...);
    return *this;
  }

  // The parameters from an options struct's fields (see options.hpp), with its
  // rules and static checks. Options::describe(schema) describes them, or the
  // given function does.
  template <class Options>
  NodeSpec& options() {
    OptionsSchema<Options> schema;
    Options::describe(schema);
    return options(schema);
  }
  template <class Options>
  NodeSpec& options(void (*describe)(OptionsSchema<Options>&)) {
    OptionsSchema<Options> schema;
    describe(schema);
    return options(schema);
  }
  template <class Options>
  NodeSpec& options(const OptionsSchema<Options>& schema) {
    return set_options(schema.params(), schema.binding());
  }

  // A parameter declared in full (a contract read from a module's manifest).
  NodeSpec& param_spec(ParamSpec spec);

  // process() is safe to call from several threads at once for different ticks.
  NodeSpec& concurrent(bool yes = true) {
    concurrent_ = yes;
    return *this;
  }
  NodeSpec& factory(Factory make) {
    factory_ = std::move(make);
    return *this;
  }

  const std::string& type() const { return type_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  bool is_concurrent() const { return concurrent_; }
  NodeKind kind() const;
  const Factory& make() const { return factory_; }
  // Null when the node reads its parameters by name.
  const OptionsBinding* options_binding() const { return options_binding_.get(); }

  // Everything open() could refuse about these parameters: paths that must
  // exist, the options struct's binding, its rules and its static checks.
  // Empty when fine.
  std::vector<OptionsCheck::Problem> check_options(const Params& params, const std::filesystem::path& graph_dir) const;
  // Whether checking the options runs code of the node type: its options
  // binding has rules or static checks (for a deferred contract: its manifest
  // says so).
  bool has_code_checks() const;

  // A contract read from a module's manifest, without the code behind it (the
  // Registry makes these). `load` loads the module, whose registration attaches
  // the code to this contract in place (attach_code); check_options() calls it
  // first when `code_checks` is set, the Registry's factory on the first node.
  NodeSpec& deferred(std::function<void()> load, bool code_checks);
  bool is_deferred() const { return deferred_; }
  // Fills a deferred contract with the code of the same contract loaded from
  // its module: the port declarations and the options binding (its factory,
  // set by the Registry, reaches the module's). Pointers into this contract
  // (its ports, its parameters) stay valid. Throws std::logic_error when the
  // ports differ.
  void attach_code(const NodeSpec& loaded);
  // Takes the code out again (its module failed to register and is closed);
  // `load` is the hook for the next try.
  void detach_code(std::function<void()> load);

  // The index of a typed port declaration, or -1 when it is not in the contract.
  int input_index(const void* key) const {
    for (std::size_t i = 0; i < inputs_.size(); ++i)
      if (inputs_[i].key == key) return int(i);
    return -1;
  }
  int output_index(const void* key) const {
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (outputs_[i].key == key) return int(i);
    return -1;
  }

  const PortSpec* find_input(std::string_view name) const;
  const PortSpec* find_output(std::string_view name) const;
  const ParamSpec* find_param(std::string_view name) const;
  int input_index(std::string_view name) const;   // -1 when absent
  int output_index(std::string_view name) const;  // -1 when absent

 private:
  NodeSpec& set_options(const std::vector<ParamSpec>& params, std::shared_ptr<const OptionsBinding> binding);
  template <class T>
  void add_port(const Input<T>& p) {
    add_input(p.name, TypeName<T>::value, p.doc, false, &p);
  }
  template <class T>
  void add_port(const OptionalInput<T>& p) {
    add_input(p.name, TypeName<T>::value, p.doc, true, &p);
  }
  void add_port(const AnyInput& p) { add_input(p.name, kAnyType, p.doc, false, &p); }
  template <class T>
  void add_port(const Output<T>& p) {
    add_output(p.name, TypeName<T>::value, p.doc, &p);
  }

  std::string type_;
  std::string doc_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::vector<ParamSpec> params_;
  std::shared_ptr<const OptionsBinding> options_binding_;
  bool concurrent_ = false;
  Factory factory_;
  bool deferred_ = false;
  bool deferred_code_checks_ = false;
  std::function<void()> load_code_;
};

}  // namespace visatec
