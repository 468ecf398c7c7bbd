#pragma once
// Module manifests: the node types and value types a module (a plugin library)
// registers, with their whole contracts, in a JSON file beside the module
// (X.so -> X.json). `visatec-manifest MODULE` writes it at build time (CMake's
// visatec_add_plugin and visatec_add_module run it); Registry::add_manifest
// reads it, so a program knows every node type without loading any module and
// loads a module only when one of its node types is first needed.
//
//   {"visatec_manifest": 1, "abi": 2, "module": "image.so",
//    "value_types": [{"name", "doc", "cpp_type", "literal"}],
//    "node_types": [{"type", "doc", "kind", "concurrent", "options_checks",
//                    "inputs": [{"name", "type", "doc", "optional"}], "outputs": [{"name", "type", "doc"}],
//                    "params": [{"name", "type", "doc", "default", "required", "minimum", "maximum",
//                                "choices", "length", "path", "existing_path", "int_limits"}]}]}
//
// `literal`: the value type parses a YAML literal (a feedback seed);
// `options_checks`: the node type's options have rules or static checks, code
// that only its module can run.
#include <filesystem>
#include <string>
#include <vector>

#include "visatec/engine/node_spec.hpp"

namespace visatec {

class Registry;

inline constexpr int kManifestFormat = 1;

struct ManifestValueType {
  std::string name;
  std::string doc;
  std::string cpp_type;
  bool literal = false;
};

struct ManifestNodeType {
  NodeSpec contract;  // ports and parameters; no factory, no options binding
  bool code_checks = false;
};

struct ModuleManifest {
  std::filesystem::path file;    // the manifest
  std::filesystem::path module;  // the module it describes (absolute)
  std::vector<ManifestValueType> value_types;
  std::vector<ManifestNodeType> node_types;
};

// Where the manifest of a module lies: beside it, the extension replaced by .json.
std::filesystem::path manifest_path_for(const std::filesystem::path& module);

// Reads and checks a manifest, and that its module exists. Throws
// RegistryError "module manifest 'FILE': why".
ModuleManifest read_manifest(const std::filesystem::path& file);

// The manifest text for `module`, loaded into `registry`: the node types and
// value types it registered there.
std::string manifest_json(const Registry& registry, const std::filesystem::path& module,
                          const std::vector<std::string>& node_types, const std::vector<std::string>& value_types);

// `visatec nodes --json`: each contract as a manifest writes it, with the
// module it comes from ("module": the library, null when registered in-process).
std::string node_types_json(const Registry& registry, const std::vector<const NodeSpec*>& specs);

// One contract, compact: equal texts mean equal contracts.
std::string node_contract_json(const NodeSpec& spec);

}  // namespace visatec
