#pragma once
// Registry: every node type and value type a run can use. Built-in areas add
// theirs through explicit calls (no static initialisers a linker could drop);
// plugins add theirs through their entry point when loaded. This is the seed's
// Dynamic Module Service: modules found by the contract they publish. A module
// with a manifest (module_manifest.hpp) publishes it without being loaded: its
// node types are known from the manifest, and the module is loaded when one of
// them is first needed (a node is made, or options checked by code).
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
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

  // A plugin: through its manifest when one lies beside it (X.so -> X.json,
  // see add_manifest), else the shared library is loaded and its entry point
  // run at once. Loading the same file twice is a no-op. Throws RegistryError
  // naming the file and the cause.
  void load_plugin(const std::filesystem::path& library);
  // Loads the shared library and runs its entry point now, manifest or not.
  void load_library(const std::filesystem::path& library);
  // The libraries loaded so far (plugins and modules), in load order.
  const std::vector<std::filesystem::path>& plugins() const { return plugin_paths_; }

  // Reads a module manifest: its node types and value types are registered at
  // once, with factories and literal parsers that load the module on first
  // use. Reading the same manifest twice is a no-op. Throws RegistryError
  // naming the file when it is malformed, its module is missing or a type is
  // offered twice; nothing of it is registered then.
  void add_manifest(const std::filesystem::path& manifest);
  // Every manifest (*.json) in `directory`, in name order.
  void add_module_directory(const std::filesystem::path& directory);
  // Loads the module a node type was read from (no-op when its code is loaded
  // or it has no module). Throws RegistryError.
  void load_module_of(std::string_view node_type);
  // The library a node type comes from (a module or plugin); empty when it
  // was registered in-process.
  std::filesystem::path module_of(std::string_view node_type) const;
  // Called with each library after it loaded (tests count them).
  void on_library_loaded(std::function<void(const std::filesystem::path&)> hook) { library_loaded_ = std::move(hook); }

 private:
  struct Module;
  Module* find_module(const std::filesystem::path& library) const;
  void load_module(Module& module);
  void check_spec(const NodeSpec& spec) const;

  std::map<std::string, NodeSpec, std::less<>> nodes_;
  std::map<std::string, TypeInfo, std::less<>> types_;
  std::string loading_library_ = "built-in";  // who add_type_info() is called by
  std::vector<std::filesystem::path> plugin_paths_;
  std::vector<std::shared_ptr<void>> plugin_handles_;  // declared first of the code's owners: closed last
  std::vector<std::unique_ptr<Module>> modules_;
  std::map<std::string, Module*, std::less<>> node_modules_;  // node type -> the library offering it
  std::map<std::string, Module*, std::less<>> type_modules_;  // value type -> the manifest offering it
  Module* loading_module_ = nullptr;                          // whose entry point runs now
  std::recursive_mutex load_mutex_;                           // a plugin may load another
  std::function<void(const std::filesystem::path&)> library_loaded_;
};

// Why Registry::add_spec would refuse a contract (no name, no factory, a port
// declared twice, an invalid default), or "" when it is fine.
std::string contract_problem(const NodeSpec& spec);

// The closest candidate to `name` by edit distance, or "" when none is close.
std::string nearest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace visatec
