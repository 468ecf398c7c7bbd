#include "plugin_loading.hpp"

#include "names.hpp"

namespace visatec::detail {

std::vector<std::filesystem::path> load_plugins(const YamlDocument& doc, const YAML::Node& root,
                                                const std::vector<std::filesystem::path>& extra,
                                                const GraphParameters& params, const std::filesystem::path& base,
                                                Registry& registry, const Report& report) {
  std::vector<std::filesystem::path> loaded;
  for (const auto& path : extra) {
    try {
      registry.load_plugin(path);
      loaded.push_back(path);
    } catch (const RegistryError& e) {
      report({doc.top(), std::string("--plugin: ") + e.what(), {}});
    }
  }
  const YAML::Node plugins = root["plugins"];
  if (!plugins) return loaded;
  if (!plugins.IsSequence()) {
    report({doc.value_location(key_node(root, "plugins"), plugins),
            std::string("'plugins' must be a list of library paths, not ") + yaml_kind(plugins), {}});
    return loaded;
  }
  for (const auto& entry : plugins) {
    if (!entry.IsScalar()) {
      report({doc.where(entry), std::string("a plugin entry must be a path, not ") + yaml_kind(entry), {}});
      continue;
    }
    bool substituted = false;
    auto value = params.substitute(entry, substituted, report);
    if (substituted && !value) continue;
    const std::string text = value ? (std::holds_alternative<std::string>(*value) ? std::get<std::string>(*value)
                                                                                   : format_param(*value))
                                   : entry.Scalar();
    std::filesystem::path path(text);
    if (path.is_relative()) path = base / path;  // relative to the graph file
    std::error_code exists_error;
    if (!std::filesystem::exists(path, exists_error)) {
      report({doc.where(entry), "plugin file " + quote(text) + " does not exist (looked for " +
                                    path.lexically_normal().string() + "; plugin paths are relative to the graph file)",
              {}});
      continue;
    }
    try {
      registry.load_plugin(path);
      loaded.push_back(path);
    } catch (const RegistryError& e) {
      report({doc.where(entry), e.what(), {}});
    }
  }
  return loaded;
}

}  // namespace visatec::detail
