// visatec nodes [TYPE] [--json] [--plugin LIB] [--python FILE]: every node
// type with its ports and parameters, like gst-inspect.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "registry_setup.hpp"
#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/python_nodes.hpp"

namespace visatec::cli {

namespace {

void print_spec(const Registry& registry, const NodeSpec& spec) {
  std::cout << spec.type() << "  (" << to_string(spec.kind()) << (spec.is_concurrent() ? ", concurrent" : ", serial")
            << ")\n  " << spec.doc() << "\n";
  if (const auto module = registry.module_of(spec.type()); !module.empty()) std::cout << "  module: " << module.string() << "\n";
  auto ports = [](const char* title, const std::vector<PortSpec>& list) {
    std::cout << "\n  " << title << ":\n";
    if (list.empty()) std::cout << "    (none)\n";
    for (const auto& p : list) {
      std::string name = p.name + (p.optional ? " (optional)" : "");
      std::printf("    %-22s %-14s %s\n", name.c_str(), p.type.c_str(), p.doc.c_str());
    }
  };
  ports("inputs", spec.inputs());
  ports("outputs", spec.outputs());
  std::cout << "\n  params:\n";
  if (spec.params().empty()) std::cout << "    (none)\n";
  for (const auto& p : spec.params()) {
    std::string def = p.default_value ? "= " + format_param(*p.default_value) : "(required)";
    std::string limits;
    if (p.minimum || p.maximum)
      limits = " in [" + (p.minimum ? format_param(*p.minimum) : "-inf") + ", " +
               (p.maximum ? format_param(*p.maximum) : "inf") + "]";
    if (!p.choices.empty()) {
      limits = " one of {";
      for (std::size_t i = 0; i < p.choices.size(); ++i) limits += (i ? ", " : "") + format_param(p.choices[i]);
      limits += "}";
    }
    std::printf("    %-22s %-10s %s%s\n      %s\n", p.name.c_str(), to_string(p.type), def.c_str(), limits.c_str(),
                p.doc.c_str());
  }
}

}  // namespace

void add_nodes_command(CLI::App& app, CommandResult& result) {
  auto type = std::make_shared<std::string>();
  auto json_output = std::make_shared<bool>(false);
  auto plugins = std::make_shared<std::vector<std::string>>();
  auto python_files = std::make_shared<std::vector<std::string>>();
  CLI::App* nodes = app.add_subcommand("nodes", "list node types, or describe one, with ports and parameters");
  nodes->add_option("type", *type, "a node type, e.g. image.GaussianBlur");
  nodes->add_flag("--json", *json_output,
                  "print a JSON array of {type, doc, kind, concurrent, options_checks, inputs:[{name,type,doc,optional}], "
                  "outputs, params:[{name,type,default,required,doc,...}], module}, as the modules' manifests hold them");
  nodes->add_option("--plugin", *plugins, "load a plugin library first (repeatable)")->take_all();
  nodes->add_option("--python", *python_files, "load the node classes of a Python file first (repeatable)")->take_all();
  nodes->callback([&result, type, json_output, plugins, python_files] {
    Registry registry;
    if (!setup_registry(registry, *plugins)) {
      result.exit_code = 2;
      return;
    }
    for (const auto& file : *python_files) {
      try {
        load_python_nodes(registry, file);
      } catch (const RegistryError& e) {
        std::cerr << file << ":1:1: error: " << e.what() << "\n";
        result.exit_code = 2;
        return;
      }
    }
    std::vector<const NodeSpec*> specs;
    if (!type->empty()) {
      const NodeSpec* spec = registry.find_node(*type);
      if (!spec) {
        std::string near = nearest_name(*type, registry.node_type_names());
        std::cerr << "visatec: error: unknown node type '" << *type << "'"
                  << (near.empty() ? "" : "; did you mean '" + near + "'?") << "\n";
        result.exit_code = 2;
        return;
      }
      specs.push_back(spec);
    } else {
      specs = registry.nodes();
    }
    if (*json_output) {
      std::cout << node_types_json(registry, specs) << "\n";
      return;
    }
    if (!type->empty()) {
      print_spec(registry, *specs.front());
      return;
    }
    for (const auto* s : specs) {
      std::string doc = s->doc();
      if (auto dot = doc.find(". "); dot != std::string::npos) doc = doc.substr(0, dot + 1);
      std::printf("%-30s %s\n", s->type().c_str(), doc.c_str());
    }
    std::cout << "\n" << specs.size() << " node types; `visatec nodes TYPE` describes one\n";
  });
}

}  // namespace visatec::cli
