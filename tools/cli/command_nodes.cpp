// visatec nodes [TYPE] [--json] [--plugin LIB]: every node type with its ports
// and parameters, like gst-inspect.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "registry_setup.hpp"

namespace visatec::cli {

namespace {

nlohmann::json to_json(const ParamValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json spec_json(const NodeSpec& spec) {
  using nlohmann::json;
  auto ports = [](const std::vector<PortSpec>& list, bool inputs) {
    json out = json::array();
    for (const auto& p : list) {
      json port = {{"name", p.name}, {"type", p.type}, {"doc", p.doc}};
      if (inputs) port["optional"] = p.optional;
      out.push_back(port);
    }
    return out;
  };
  json params = json::array();
  for (const auto& p : spec.params()) {
    json param = {{"name", p.name}, {"type", to_string(p.type)}, {"doc", p.doc},
                  {"default", p.default_value ? to_json(*p.default_value) : json(nullptr)},
                  {"required", p.required()}};
    if (p.minimum) param["minimum"] = *p.minimum;
    if (p.maximum) param["maximum"] = *p.maximum;
    if (!p.choices.empty()) {
      json choices = json::array();
      for (const auto& c : p.choices) choices.push_back(to_json(c));
      param["choices"] = choices;
    }
    if (p.length) param["length"] = *p.length;
    if (p.path) param["path"] = true;
    params.push_back(param);
  }
  return {{"type", spec.type()},       {"doc", spec.doc()},         {"kind", to_string(spec.kind())},
          {"concurrent", spec.is_concurrent()}, {"inputs", ports(spec.inputs(), true)},
          {"outputs", ports(spec.outputs(), false)}, {"params", params}};
}

void print_spec(const NodeSpec& spec) {
  std::cout << spec.type() << "  (" << to_string(spec.kind()) << (spec.is_concurrent() ? ", concurrent" : ", serial")
            << ")\n  " << spec.doc() << "\n";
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
  CLI::App* nodes = app.add_subcommand("nodes", "list node types, or describe one, with ports and parameters");
  nodes->add_option("type", *type, "a node type, e.g. image.GaussianBlur");
  nodes->add_flag("--json", *json_output,
                  "print a JSON array of {type, doc, inputs:[{name,type,doc}], outputs, params:[{name,type,default,doc}]}");
  nodes->add_option("--plugin", *plugins, "load a plugin library first (repeatable)")->take_all();
  nodes->callback([&result, type, json_output, plugins] {
    Registry registry;
    if (!setup_registry(registry, *plugins)) {
      result.exit_code = 2;
      return;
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
      nlohmann::json out = nlohmann::json::array();
      for (const auto* s : specs) out.push_back(spec_json(*s));
      std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      return;
    }
    if (!type->empty()) {
      print_spec(*specs.front());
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
