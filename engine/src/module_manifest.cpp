#include "visatec/engine/module_manifest.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "visatec/engine/plugin.hpp"
#include "visatec/engine/registry.hpp"

namespace visatec {

namespace {

using nlohmann::json;

// JSON has no infinities or NaN: they are written as the strings "inf", "-inf", "nan".
json number_json(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json to_json(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          return number_json(x);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          json out = json::array();
          for (double e : x) out.push_back(number_json(e));
          return out;
        } else {
          return json(x);
        }
      },
      v);
}

json param_json(const ParamSpec& p) {
  json param = {{"name", p.name},
                {"type", to_string(p.type)},
                {"doc", p.doc},
                {"default", p.default_value ? to_json(*p.default_value) : json(nullptr)},
                {"required", p.required()}};
  if (p.minimum) param["minimum"] = number_json(*p.minimum);
  if (p.maximum) param["maximum"] = number_json(*p.maximum);
  if (!p.choices.empty()) {
    json choices = json::array();
    for (const auto& c : p.choices) choices.push_back(to_json(c));
    param["choices"] = choices;
  }
  if (p.length) param["length"] = *p.length;
  if (p.path) param["path"] = true;
  if (p.existing_path) param["existing_path"] = true;
  if (p.output_file) param["output_file"] = p.extensions;
  if (p.int_limits) param["int_limits"] = {p.int_limits->first, p.int_limits->second};
  return param;
}

json contract(const NodeSpec& spec) {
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
  for (const auto& p : spec.params()) params.push_back(param_json(p));
  return {{"type", spec.type()},
          {"doc", spec.doc()},
          {"kind", to_string(spec.kind())},
          {"concurrent", spec.is_concurrent()},
          {"options_checks", spec.has_code_checks()},
          {"inputs", ports(spec.inputs(), true)},
          {"outputs", ports(spec.outputs(), false)},
          {"params", params}};
}

std::string dump(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

// Reads a manifest, naming the file and the entry in every complaint.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw RegistryError("module manifest '" + file_.string() + "': " + why);
  }

  const json& member(const json& object, const char* key, const std::string& where) const {
    if (!object.is_object()) fail(where + " is not an object");
    auto it = object.find(key);
    if (it == object.end()) fail(where + " has no '" + key + "'");
    return *it;
  }
  std::string text(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_string()) fail(where + "." + key + " must be a string");
    return v.get<std::string>();
  }
  bool flag(const json& object, const char* key, const std::string& where, bool fallback) const {
    if (!object.is_object() || !object.contains(key)) return fallback;
    const json& v = object.at(key);
    if (!v.is_boolean()) fail(where + "." + key + " must be true or false");
    return v.get<bool>();
  }
  const json& list(const json& object, const char* key, const std::string& where) const {
    const json& v = member(object, key, where);
    if (!v.is_array()) fail(where + "." + key + " must be a list");
    return v;
  }
  double number(const json& v, const std::string& where) const {
    if (v.is_string()) {
      const auto& text = v.get_ref<const std::string&>();
      if (text == "inf") return std::numeric_limits<double>::infinity();
      if (text == "-inf") return -std::numeric_limits<double>::infinity();
      if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    if (!v.is_number()) fail(where + " must be a number");
    return v.get<double>();
  }

  ParamValue value(const json& v, ParamType type, const std::string& where) const {
    switch (type) {
      case ParamType::Bool:
        if (!v.is_boolean()) fail(where + " must be true or false");
        return v.get<bool>();
      case ParamType::Int:
        if (!v.is_number_integer()) fail(where + " must be a whole number");
        return v.get<std::int64_t>();
      case ParamType::Float: return number(v, where);
      case ParamType::String:
        if (!v.is_string()) fail(where + " must be a string");
        return v.get<std::string>();
      case ParamType::FloatList: {
        if (!v.is_array()) fail(where + " must be a list of numbers");
        std::vector<double> out;
        for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], where + "[" + std::to_string(i) + "]"));
        return out;
      }
    }
    fail(where + ": unknown type");
  }

  ParamSpec param(const json& j, const std::string& where) const {
    ParamSpec p;
    p.name = text(j, "name", where);
    const std::string type = text(j, "type", where);
    bool known = false;
    for (ParamType t : {ParamType::Bool, ParamType::Int, ParamType::Float, ParamType::String, ParamType::FloatList})
      if (type == to_string(t)) {
        p.type = t;
        known = true;
      }
    if (!known) fail(where + ".type '" + type + "' is not bool, int, float, string or float_list");
    p.doc = text(j, "doc", where);
    const json& def = member(j, "default", where);
    if (!def.is_null()) p.default_value = value(def, p.type, where + ".default");
    if (j.contains("minimum")) p.minimum = number(j["minimum"], where + ".minimum");
    if (j.contains("maximum")) p.maximum = number(j["maximum"], where + ".maximum");
    if (j.contains("choices")) {
      const json& choices = list(j, "choices", where);
      for (std::size_t i = 0; i < choices.size(); ++i) {
        const json& c = choices[i];
        const std::string at = where + ".choices[" + std::to_string(i) + "]";
        if (c.is_string()) p.choices.emplace_back(c.get<std::string>());
        else if (c.is_number_integer()) p.choices.emplace_back(c.get<std::int64_t>());
        else if (c.is_number()) p.choices.emplace_back(c.get<double>());
        else fail(at + " must be a string or a number");
      }
    }
    if (j.contains("length")) {
      if (!j["length"].is_number_unsigned()) fail(where + ".length must be a count");
      p.length = j["length"].get<std::size_t>();
    }
    p.path = flag(j, "path", where, false);
    p.existing_path = flag(j, "existing_path", where, false);
    if (j.contains("output_file")) {
      const json& e = j["output_file"];
      if (!e.is_array()) fail(where + ".output_file must be a list of extensions");
      for (const auto& x : e) {
        if (!x.is_string()) fail(where + ".output_file must be a list of extensions");
        p.extensions.push_back(x.get<std::string>());
      }
      p.output_file = true;
    }
    if (j.contains("int_limits")) {
      const json& l = j["int_limits"];
      if (!l.is_array() || l.size() != 2 || !l[0].is_number_integer() || !l[1].is_number_integer())
        fail(where + ".int_limits must be two whole numbers");
      p.int_limits = std::make_pair(l[0].get<std::int64_t>(), l[1].get<std::int64_t>());
    }
    return p;
  }

  ManifestNodeType node(const json& j, const std::string& where) const {
    ManifestNodeType out;
    NodeSpec& spec = out.contract;
    spec = NodeSpec(text(j, "type", where), text(j, "doc", where));
    const std::string at = where + " (" + spec.type() + ")";
    const json& inputs = list(j, "inputs", at);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string w = at + ".inputs[" + std::to_string(i) + "]";
      spec.add_input(text(inputs[i], "name", w), text(inputs[i], "type", w), text(inputs[i], "doc", w),
                     flag(inputs[i], "optional", w, false));
    }
    const json& outputs = list(j, "outputs", at);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      const std::string w = at + ".outputs[" + std::to_string(i) + "]";
      spec.add_output(text(outputs[i], "name", w), text(outputs[i], "type", w), text(outputs[i], "doc", w));
    }
    const json& params = list(j, "params", at);
    for (std::size_t i = 0; i < params.size(); ++i) spec.param_spec(param(params[i], at + ".params[" + std::to_string(i) + "]"));
    spec.concurrent(flag(j, "concurrent", at, false));
    out.code_checks = flag(j, "options_checks", at, false);
    return out;
  }

  ModuleManifest read() const {
    std::ifstream in(file_, std::ios::binary);
    if (!in) fail("cannot be read");
    std::stringstream text_stream;
    text_stream << in.rdbuf();
    json root;
    try {
      root = json::parse(text_stream.str());
    } catch (const json::exception& e) {
      fail(std::string("is not valid JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("visatec_manifest")) fail("is not a visatec module manifest (no 'visatec_manifest')");
    if (!root["visatec_manifest"].is_number_integer() || root["visatec_manifest"].get<int>() != kManifestFormat)
      fail("has format " + root["visatec_manifest"].dump() + ", this visatec reads format " + std::to_string(kManifestFormat));
    const json& abi = member(root, "abi", "the manifest");
    if (!abi.is_number_integer() || abi.get<int>() != VISATEC_PLUGIN_ABI_VERSION)
      fail("its module was built for plugin ABI " + abi.dump() + ", this visatec has ABI " +
           std::to_string(VISATEC_PLUGIN_ABI_VERSION) + ": rebuild it");
    ModuleManifest m;
    m.file = file_;
    const std::filesystem::path module = text(root, "module", "the manifest");
    if (module.empty()) fail("names no module");
    m.module = (module.is_absolute() ? module : file_.parent_path() / module).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(m.module, ec))
      fail("its module '" + module.string() + "' does not exist (looked for " + m.module.string() + ")");
    const json& types = list(root, "value_types", "the manifest");
    for (std::size_t i = 0; i < types.size(); ++i) {
      const std::string w = "value_types[" + std::to_string(i) + "]";
      m.value_types.push_back({text(types[i], "name", w), text(types[i], "doc", w), text(types[i], "cpp_type", w),
                               flag(types[i], "literal", w, false)});
    }
    const json& nodes = list(root, "node_types", "the manifest");
    for (std::size_t i = 0; i < nodes.size(); ++i) m.node_types.push_back(node(nodes[i], "node_types[" + std::to_string(i) + "]"));
    return m;
  }

 private:
  std::filesystem::path file_;
};

}  // namespace

std::filesystem::path manifest_path_for(const std::filesystem::path& module) {
  std::filesystem::path manifest = module;
  return manifest.replace_extension(".json");
}

ModuleManifest read_manifest(const std::filesystem::path& file) {
  try {
    return Reader(file).read();
  } catch (const RegistryError&) {
    throw;
  } catch (const std::exception& e) {
    throw RegistryError("module manifest '" + file.string() + "': " + e.what());
  }
}

std::string manifest_json(const Registry& registry, const std::filesystem::path& module,
                          const std::vector<std::string>& node_types, const std::vector<std::string>& value_types) {
  json types = json::array();
  for (const auto& name : value_types) {
    const TypeInfo* info = registry.find_type(name);
    if (!info) throw RegistryError("manifest of '" + module.string() + "': no value type '" + name + "'");
    types.push_back({{"name", info->name}, {"doc", info->doc}, {"cpp_type", info->cpp_type},
                     {"literal", bool(info->from_literal)}});
  }
  json nodes = json::array();
  for (const auto& type : node_types) {
    const NodeSpec* spec = registry.find_node(type);
    if (!spec) throw RegistryError("manifest of '" + module.string() + "': no node type '" + type + "'");
    nodes.push_back(contract(*spec));
  }
  json root = {{"visatec_manifest", kManifestFormat},
               {"abi", VISATEC_PLUGIN_ABI_VERSION},
               {"module", module.filename().string()},
               {"value_types", types},
               {"node_types", nodes}};
  return dump(root, 2) + "\n";
}

std::string node_types_json(const Registry& registry, const std::vector<const NodeSpec*>& specs) {
  json out = json::array();
  for (const NodeSpec* spec : specs) {
    json j = contract(*spec);
    const std::filesystem::path module = registry.module_of(spec->type());
    j["module"] = module.empty() ? json(nullptr) : json(module.string());
    out.push_back(std::move(j));
  }
  return dump(out, 2);
}

std::string node_contract_json(const NodeSpec& spec) { return dump(contract(spec), -1); }

}  // namespace visatec
