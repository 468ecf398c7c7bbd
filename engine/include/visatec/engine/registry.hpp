#pragma once
// Registry: every node type and value type a run can use. Built-in areas add
// theirs through explicit calls (no static initialisers a linker could drop);
// plugins add theirs through their entry point when loaded. This is the seed's
// Dynamic Module Service: modules found by the contract they publish.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "visatec/engine/literal.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/node_spec.hpp"
#include "visatec/engine/value.hpp"

namespace visatec {

struct TypeInfo {
  std::string name;
  std::string doc;
  // Reads the type's literal form (a feedback seed, say), throwing
  // LiteralError (or any std::exception) with why not; empty when the type has
  // no literal form.
  std::function<Value(const Literal&)> from_literal;
  // The C++ type behind the name (typeid's mangled name, equal across
  // libraries) and who registered it: "built-in" or a plugin's file.
  std::string cpp_type;
  std::string library;
};

class RegistryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Registry {
 public:
  Registry();  // knows the built-in value types
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  ~Registry();

  template <class NodeType>
  void add() {
    NodeSpec spec = NodeType::spec();
    if (!spec.make()) spec.factory([] { return std::make_unique<NodeType>(); });
    add_spec(std::move(spec));
  }
  void add_spec(NodeSpec spec);  // throws RegistryError on a duplicate or invalid contract

  template <class T>
  void add_type(std::string doc, std::function<Value(const Literal&)> from_literal = {}) {
    add_type_info(TypeInfo{TypeName<T>::value, std::move(doc), std::move(from_literal), typeid(T).name(), {}});
  }
  // A second registration of a name for the same C++ type keeps the first; for
  // another C++ type it throws RegistryError naming both libraries.
  void add_type_info(TypeInfo info);

  const NodeSpec* find_node(std::string_view type) const;
  const TypeInfo* find_type(std::string_view name) const;
  std::vector<const NodeSpec*> nodes() const;  // sorted by type name
  std::vector<const TypeInfo*> types() const;
  std::vector<std::string> node_type_names() const;

  // Loads a plugin shared library and runs its entry point. Loading the same
  // file twice is a no-op. Throws RegistryError naming the file and the cause.
  void load_plugin(const std::filesystem::path& library);
  const std::vector<std::filesystem::path>& plugins() const { return plugin_paths_; }

 private:
  std::map<std::string, NodeSpec, std::less<>> nodes_;
  std::map<std::string, TypeInfo, std::less<>> types_;
  std::string loading_library_ = "built-in";  // who add_type_info() is called by
  std::vector<std::filesystem::path> plugin_paths_;
  std::vector<std::shared_ptr<void>> plugin_handles_;
};

// Why Registry::add_spec would refuse a contract (no name, no factory, a port
// declared twice, an invalid default), or "" when it is fine.
std::string contract_problem(const NodeSpec& spec);

// The closest candidate to `name` by edit distance, or "" when none is close.
std::string nearest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace visatec
