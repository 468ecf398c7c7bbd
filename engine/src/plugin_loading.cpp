#include "plugin_loading.hpp"

#include "names.hpp"
#include "visatec/engine/python_nodes.hpp"

namespace visatec::detail {

namespace {

struct ListedFile {
  std::filesystem::path path;
  YAML::Node entry;
};

// The existing files a top-level list names (`plugins:`, `python:`), relative
// to the graph file, ${params} substituted; the others are reported.
// `entry` names one entry ("plugin"), `paths` what the list holds ("library").
std::vector<ListedFile> listed_files(const YamlDocument& doc, const YAML::Node& root, const std::string& key,
                                     const std::string& entry_word, const std::string& paths,
                                     const std::string& file_word, const GraphParameters& params,
                                     const std::filesystem::path& base, const Report& report) {
  std::vector<ListedFile> files;
  const YAML::Node list = root[key];
  if (!list) return files;
  if (!list.IsSequence()) {
    report({doc.value_location(key_node(root, key), list),
            "'" + key + "' must be a list of " + paths + " paths, not " + yaml_kind(list), {}});
    return files;
  }
  for (const auto& entry : list) {
    if (!entry.IsScalar()) {
      report({doc.where(entry), "a " + entry_word + " entry must be a path, not " + yaml_kind(entry), {}});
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
      report({doc.where(entry), file_word + " file " + quote(text) + " does not exist (looked for " +
                                    path.lexically_normal().string() + "; " + entry_word +
                                    " paths are relative to the graph file)",
              {}});
      continue;
    }
    files.push_back({path, entry});
  }
  return files;
}

}  // namespace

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
  for (const auto& [path, entry] : listed_files(doc, root, "plugins", "plugin", "library", "plugin", params, base, report)) {
    try {
      registry.load_plugin(path);
      loaded.push_back(path);
    } catch (const RegistryError& e) {
      report({doc.where(entry), e.what(), {}});
    }
  }
  return loaded;
}

void load_python_files(const YamlDocument& doc, const YAML::Node& root, const GraphParameters& params,
                       const std::filesystem::path& base, Registry& registry, const Report& report) {
  for (const auto& [path, entry] : listed_files(doc, root, "python", "python", "Python file", "Python", params, base, report)) {
    try {
      load_python_nodes(registry, path);
    } catch (const RegistryError& e) {
      report({doc.where(entry), e.what(), {}});
    }
  }
}

}  // namespace visatec::detail
