#include "visatec/engine/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <set>

#include <spdlog/spdlog.h>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/sanitizers.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/formats/object_estimate_2d.hpp"
#include "visatec/engine/formats/object_hypotheses.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/module_manifest.hpp"
#include "visatec/engine/plugin.hpp"

namespace visatec {

namespace {

std::array<double, 6> six_numbers(const Literal& literal) {
  if (literal.as_list().size() != 6) throw LiteralError("a pose needs 6 numbers [x, y, z, rx, ry, rz]");
  const auto v = literal.as_doubles();
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

}  // namespace

Registry::Registry() {
  add_type<cv::Mat>("an image (cv::Mat, any depth and channel count), shared without copies");
  add_type<bool>("a boolean", [](const Literal& l) { return Value::make(l.as_bool()); });
  add_type<std::int64_t>("a 64-bit integer", [](const Literal& l) { return Value::make(l.as_int()); });
  add_type<double>("a double", [](const Literal& l) { return Value::make(l.as_double()); });
  add_type<std::string>("a string", [](const Literal& l) { return Value::make(l.as_string()); });
  add_type<std::vector<double>>("a list of doubles", [](const Literal& l) { return Value::make(l.as_doubles()); });
  add_type<Pose>("a rigid transform [x, y, z, rx, ry, rz] (metres, rotation vector)",
                 [](const Literal& l) { return Value::make(Pose::from_array(six_numbers(l))); });
  add_type<RobotState>("the robot's tool pose wMt and motion status");
  // Its YAML form for seeds (hold, move_to, move_by) is the robot area's
  // (register_robot_nodes), which adds it to this registration.
  add_type<RobotCommand>("a robot motion: hold, move_to wMt or move_by tMt'");
  add_type<CameraModel>("pin-hole intrinsics, distortion and camera pose wMc");
  add_type<Keypoints>("image keypoints with a response and named attributes");
  add_type<ObjectEstimate2D>("an object's image position, in-plane angle and confidence");
  add_type<ObjectHypotheses>("ranked 6-DOF object hypotheses (cMo, theta, phi, alpha, scale, u, v, confidence)");
}

// A library that registers node and value types: a plugin loaded at once, or
// a module read from its manifest and loaded on first need.
struct Registry::Module {
  std::filesystem::path library;   // canonical
  std::filesystem::path given;     // as named by the caller or the manifest, for messages
  std::filesystem::path manifest;  // empty: no manifest
  bool loaded = false;
  std::vector<std::string> node_types;   // from the manifest: deferred until loaded
  std::vector<std::string> value_types;  // from the manifest, those it registered first
  // The loaded code behind the manifest's contracts.
  std::map<std::string, NodeSpec::Factory, std::less<>> factories;
  std::map<std::string, decltype(TypeInfo::from_literal), std::less<>> parsers;
  std::set<std::string, std::less<>> registered_types;
  // Value types another library registered first, to which this one adds the
  // literal parser (the manifest's entry says `literal`).
  std::set<std::string, std::less<>> parser_types;

  std::string describe() const {
    return "plugin '" + given.string() + "'" + (manifest.empty() ? "" : " (manifest '" + manifest.string() + "')");
  }
};

Registry::~Registry() {
  // Node specs, factories and parsers are code in plugins: drop them before
  // the libraries close.
  nodes_.clear();
  types_.clear();
  modules_.clear();
}

namespace {

std::filesystem::path canonical_path(const std::filesystem::path& path) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : canonical;
}

}  // namespace

std::string contract_problem(const NodeSpec& spec) {
  if (spec.type().empty()) return "a node type needs a name";
  if (!spec.make()) return "node type '" + spec.type() + "' has no factory";
  auto duplicate = [&](const std::vector<PortSpec>& ports, const char* what) -> std::string {
    for (std::size_t i = 0; i < ports.size(); ++i)
      for (std::size_t j = i + 1; j < ports.size(); ++j)
        if (ports[i].name == ports[j].name)
          return "node type '" + spec.type() + "' declares " + what + " '" + ports[i].name + "' twice";
    return {};
  };
  if (std::string why = duplicate(spec.inputs(), "input"); !why.empty()) return why;
  if (std::string why = duplicate(spec.outputs(), "output"); !why.empty()) return why;
  for (const auto& p : spec.params())
    if (p.default_value) {
      std::string why = p.check(*p.default_value);
      if (!why.empty()) return "node type '" + spec.type() + "': default of " + why;
    }
  return {};
}

void Registry::check_spec(const NodeSpec& spec) const {
  if (std::string why = contract_problem(spec); !why.empty()) throw RegistryError(why);
}

void Registry::add_spec(NodeSpec spec) {
  check_spec(spec);
  if (auto it = nodes_.find(spec.type()); it != nodes_.end()) {
    // The module of a manifest registers a contract the manifest announced:
    // the code goes into the contract already known, in place.
    auto owner = node_modules_.find(spec.type());
    Module* module = owner == node_modules_.end() ? nullptr : owner->second;
    if (module && module == loading_module_ && it->second.is_deferred() && !module->factories.count(spec.type())) {
      if (node_contract_json(it->second) != node_contract_json(spec))
        throw RegistryError("node type '" + spec.type() + "' differs from its manifest '" + module->manifest.string() +
                            "' (the manifest is older than the module: rebuild it)");
      it->second.attach_code(spec);
      module->factories[spec.type()] = spec.make();
      return;
    }
    throw RegistryError("node type '" + spec.type() + "' is registered twice" +
                        (module && module != loading_module_ ? " (first by " + module->describe() + ")" : ""));
  }
  std::string name = spec.type();
  if (loading_module_) node_modules_[name] = loading_module_;
  nodes_.emplace(std::move(name), std::move(spec));
}

void Registry::add_type_info(TypeInfo info) {
  if (info.library.empty()) info.library = loading_library_;
  if (auto it = types_.find(info.name); it != types_.end()) {
    const TypeInfo& first = it->second;
    if (!info.cpp_type.empty() && !first.cpp_type.empty() && info.cpp_type != first.cpp_type)
      throw RegistryError("value type '" + info.name + "' is registered twice for different C++ types: by " +
                          first.library + " (" + first.cpp_type + ") and by " + info.library + " (" + info.cpp_type +
                          "); rename one of them");
    // The module of a manifest registers a value type the manifest announced:
    // its literal parser is the code behind the one already known.
    auto owner = type_modules_.find(info.name);
    if (loading_module_ && owner != type_modules_.end() && owner->second == loading_module_) {
      const bool parser_only = loading_module_->parser_types.count(info.name) > 0;
      if ((!parser_only && first.doc != info.doc) || bool(first.from_literal) != bool(info.from_literal))
        throw RegistryError("value type '" + info.name + "' differs from its manifest '" +
                            loading_module_->manifest.string() + "' (the manifest is older than the module: rebuild it)");
      loading_module_->parsers[info.name] = std::move(info.from_literal);
      loading_module_->registered_types.insert(info.name);
      return;
    }
    // A library may give the literal form a first registration lacked (the
    // robot area parses the engine's RobotCommand); the first one given stays.
    if (!first.from_literal && info.from_literal) it->second.from_literal = std::move(info.from_literal);
    return;
  }
  std::string name = info.name;
  types_.emplace(std::move(name), std::move(info));
}

const NodeSpec* Registry::find_node(std::string_view type) const {
  auto it = nodes_.find(type);
  return it == nodes_.end() ? nullptr : &it->second;
}

const TypeInfo* Registry::find_type(std::string_view name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<const NodeSpec*> Registry::nodes() const {
  std::vector<const NodeSpec*> out;
  for (const auto& [name, spec] : nodes_) out.push_back(&spec);
  return out;
}

std::vector<const TypeInfo*> Registry::types() const {
  std::vector<const TypeInfo*> out;
  for (const auto& [name, info] : types_) out.push_back(&info);
  return out;
}

std::vector<std::string> Registry::node_type_names() const {
  std::vector<std::string> out;
  for (const auto& [name, spec] : nodes_) out.push_back(name);
  return out;
}

Registry::Module* Registry::find_module(const std::filesystem::path& library) const {
  for (const auto& m : modules_)
    if (m->library == library) return m.get();
  return nullptr;
}

std::filesystem::path Registry::module_of(std::string_view node_type) const {
  auto it = node_modules_.find(node_type);
  return it == node_modules_.end() ? std::filesystem::path() : it->second->library;
}

void Registry::load_plugin(const std::filesystem::path& library) {
  const auto canonical = canonical_path(library);
  if (find_module(canonical)) return;
  std::error_code ec;
  const auto manifest = manifest_path_for(canonical);
  if (std::filesystem::is_regular_file(manifest, ec) && std::filesystem::exists(canonical, ec)) {
    add_manifest(manifest);
    return;
  }
  load_library(library);
}

void Registry::load_library(const std::filesystem::path& library) {
  const auto canonical = canonical_path(library);
  if (Module* known = find_module(canonical)) {
    load_module(*known);
    return;
  }
  std::error_code ec;
  if (!std::filesystem::exists(canonical, ec)) throw RegistryError("plugin '" + library.string() + "' does not exist");
  auto module = std::make_unique<Module>();
  module->library = canonical;
  module->given = library;
  modules_.push_back(std::move(module));
  try {
    load_module(*modules_.back());
  } catch (...) {
    modules_.pop_back();  // a plugin without manifest that failed leaves nothing behind
    throw;
  }
}

void Registry::load_module_of(std::string_view node_type) {
  auto it = node_modules_.find(node_type);
  if (it != node_modules_.end()) load_module(*it->second);
}

#ifdef VISATEC_ADDRESS_SANITIZER
// LeakSanitizer looks at the heap at exit, after the registry has closed its
// modules: what a module's globals or thread-locals still held would read as
// leaked from an "<unknown module>". Under ASan modules stay mapped.
constexpr int kKeepModulesMapped = RTLD_NODELETE;
#else
constexpr int kKeepModulesMapped = 0;
#endif

void Registry::load_module(Module& m) {
  std::lock_guard<std::recursive_mutex> lock(load_mutex_);
  if (m.loaded) return;
  const std::string name = m.given.string();
  const auto started = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!std::filesystem::exists(m.library, ec)) throw RegistryError(m.describe() + " does not exist");
  void* handle = ::dlopen(m.library.c_str(), RTLD_NOW | RTLD_LOCAL | kKeepModulesMapped);
  if (!handle) throw RegistryError("cannot load plugin '" + name + "': " + ::dlerror());
  std::shared_ptr<void> owner(handle, [](void* h) { ::dlclose(h); });
  using Entry = int (*)(Registry*, int);
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, VISATEC_PLUGIN_ENTRY_NAME));
  if (!entry)
    throw RegistryError("'" + name + "' is not a visatec plugin: it exports no " + VISATEC_PLUGIN_ENTRY_NAME +
                        " (write it with VISATEC_PLUGIN)");
  // A plugin that fails half-way has registered some types already; their
  // factories and parsers are code in the library, so they are taken out again
  // before the library is closed (a registry pointing into an unloaded library
  // crashes on the next lookup, or in its destructor).
  std::set<std::string, std::less<>> nodes_before, types_before;
  for (const auto& [type, spec] : nodes_) nodes_before.insert(type);
  for (const auto& [type, info] : types_) types_before.insert(type);
  auto roll_back = [&] {
    for (auto it = nodes_.begin(); it != nodes_.end();) {
      if (nodes_before.count(it->first)) {
        ++it;
        continue;
      }
      node_modules_.erase(it->first);
      it = nodes_.erase(it);
    }
    for (auto it = types_.begin(); it != types_.end();) it = types_before.count(it->first) ? std::next(it) : types_.erase(it);
    Module* self = &m;
    for (const auto& [type, factory] : m.factories) nodes_.at(type).detach_code([this, self] { load_module(*self); });
    m.factories.clear();
    m.parsers.clear();
    m.registered_types.clear();
  };
  struct Scope {  // names the plugin in what it registers, even when it throws
    Registry& registry;
    std::string saved_library;
    Module* saved_module;
    Scope(Registry& r, std::string library, Module* module)
        : registry(r), saved_library(r.loading_library_), saved_module(r.loading_module_) {
      r.loading_library_ = std::move(library);
      r.loading_module_ = module;
    }
    ~Scope() {
      registry.loading_library_ = saved_library;
      registry.loading_module_ = saved_module;
    }
  };
  int result = 0;
  {
    Scope scope(*this, "plugin '" + name + "'", &m);
    try {
      result = entry(this, VISATEC_PLUGIN_ABI_VERSION);
    } catch (const std::exception& e) {
      roll_back();
      throw RegistryError("plugin '" + name + "' failed to register: " + e.what());
    } catch (...) {
      roll_back();
      throw RegistryError("plugin '" + name + "' failed to register: an unknown exception");
    }
  }
  if (result != 0) {
    roll_back();
    throw RegistryError("plugin '" + name + "' was built for plugin ABI " + std::to_string(result) +
                        ", this visatec has ABI " + std::to_string(VISATEC_PLUGIN_ABI_VERSION) + ": rebuild it");
  }
  // What the manifest announced, the module must have registered.
  std::string missing;
  for (const auto& type : m.node_types)
    if (!m.factories.count(type)) missing += (missing.empty() ? "node type '" : ", node type '") + type + "'";
  for (const auto& type : m.value_types)
    if (!m.registered_types.count(type)) missing += (missing.empty() ? "value type '" : ", value type '") + type + "'";
  if (!missing.empty()) {
    roll_back();
    throw RegistryError(m.describe() + " does not register " + missing +
                        " of its manifest (the manifest is older than the module: rebuild it)");
  }
  m.loaded = true;
  plugin_paths_.push_back(m.library);
  plugin_handles_.push_back(std::move(owner));
  spdlog::debug("loaded {} in {:.1f} ms", m.describe(),
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
  if (library_loaded_) library_loaded_(m.library);
}

void Registry::add_manifest(const std::filesystem::path& file) {
  const auto canonical_file = canonical_path(file);
  for (const auto& m : modules_)
    if (m->manifest == canonical_file) return;
  ModuleManifest manifest = read_manifest(file);
  const auto library = canonical_path(manifest.module);
  if (Module* known = find_module(library)) {
    if (known->loaded) return;  // loaded without its manifest already: its types are here
    throw RegistryError("module manifest '" + file.string() + "': its module is announced by '" +
                        known->manifest.string() + "' already");
  }
  auto fail = [&](const std::string& why) { throw RegistryError("module manifest '" + file.string() + "': " + why); };
  // Everything is checked before anything is registered.
  std::set<std::string, std::less<>> seen;
  for (const auto& n : manifest.node_types) {
    const std::string& type = n.contract.type();
    if (!seen.insert(type).second) fail("node type '" + type + "' is listed twice");
    if (nodes_.count(type)) {
      auto owner = node_modules_.find(type);
      fail("node type '" + type + "' is registered already" +
           (owner != node_modules_.end() ? " by " + owner->second->describe() : std::string(" (in-process)")));
    }
  }
  for (const auto& t : manifest.value_types)
    if (const TypeInfo* first = find_type(t.name); first && !t.cpp_type.empty() && !first->cpp_type.empty() &&
                                                   first->cpp_type != t.cpp_type)
      fail("value type '" + t.name + "' is registered twice for different C++ types: by " + first->library + " (" +
           first->cpp_type + ") and by this module (" + t.cpp_type + "); rename one of them");

  auto owned = std::make_unique<Module>();
  Module* m = owned.get();
  m->library = library;
  m->given = manifest.module;
  m->manifest = canonical_file;
  std::vector<NodeSpec> specs;
  for (auto& n : manifest.node_types) {
    NodeSpec spec = std::move(n.contract);
    const std::string type = spec.type();
    spec.factory([this, m, type]() -> std::unique_ptr<Node> {
      load_module(*m);
      auto it = m->factories.find(type);
      if (it == m->factories.end()) throw RegistryError(m->describe() + " has no node type '" + type + "'");
      return it->second();
    });
    spec.deferred([this, m] { load_module(*m); }, n.code_checks);
    try {
      check_spec(spec);
    } catch (const RegistryError& e) {
      fail(e.what());
    }
    specs.push_back(std::move(spec));
  }
  modules_.push_back(std::move(owned));
  for (auto& spec : specs) {
    std::string type = spec.type();
    m->node_types.push_back(type);
    node_modules_[type] = m;
    nodes_.emplace(std::move(type), std::move(spec));
  }
  for (const auto& t : manifest.value_types) {
    std::function<Value(const Literal&)> parser;
    if (t.literal) {
      const std::string name = t.name;
      parser = [this, m, name](const auto& literal) -> Value {
        load_module(*m);
        auto it = m->parsers.find(name);
        if (it == m->parsers.end() || !it->second) throw RegistryError(m->describe() + " parses no '" + name + "'");
        return it->second(literal);
      };
    }
    if (auto known = types_.find(t.name); known != types_.end()) {
      // The same C++ type, registered first by another: this module may add
      // its literal form, as add_type_info() lets loaded code do.
      if (parser && !known->second.from_literal) {
        known->second.from_literal = std::move(parser);
        m->parser_types.insert(t.name);
        m->value_types.push_back(t.name);
        type_modules_[t.name] = m;
      }
      continue;
    }
    TypeInfo info{t.name, t.doc, std::move(parser), t.cpp_type, "plugin '" + manifest.module.string() + "'"};
    m->value_types.push_back(t.name);
    type_modules_[t.name] = m;
    types_.emplace(t.name, std::move(info));
  }
}

void Registry::add_module_directory(const std::filesystem::path& directory) {
  std::error_code ec;
  std::vector<std::filesystem::path> manifests;
  for (std::filesystem::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json") manifests.push_back(it->path());
  if (ec) throw RegistryError("module folder '" + directory.string() + "': " + ec.message());
  std::sort(manifests.begin(), manifests.end());
  for (const auto& file : manifests) add_manifest(file);
}

std::string nearest_name(std::string_view name, const std::vector<std::string>& candidates) {
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        std::size_t above = row[j];
        const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                          std::tolower(static_cast<unsigned char>(b[j - 1]));
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& c : candidates) {
    std::size_t d = distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Close enough to be a typo: at most a third of the name's letters differ.
  if (best_distance == std::string::npos || best_distance > std::max<std::size_t>(2, name.size() / 3)) return {};
  return best;
}

}  // namespace visatec
