#include "visatec/engine/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <iterator>
#include <set>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/keypoints.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/plugin.hpp"

namespace visatec {

namespace {

std::array<double, 6> six_numbers(const Literal& literal) {
  if (literal.as_list().size() != 6) throw LiteralError("a pose needs 6 numbers [x, y, z, rx, ry, rz]");
  const auto v = literal.as_doubles();
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Robot command literals for feedback seeds: hold, or {move_to: [...]} / {move_by: [...]}.
Value command_from_literal(const Literal& literal) {
  if (literal.is_scalar() && literal.as_string() == "hold") return Value::make(RobotCommand::hold());
  if (const Literal* to = literal.find("move_to")) return Value::make(RobotCommand::move_to(Pose::from_array(six_numbers(*to))));
  if (const Literal* by = literal.find("move_by")) return Value::make(RobotCommand::move_by(Pose::from_array(six_numbers(*by))));
  throw LiteralError("a robot command is 'hold', {move_to: [6 numbers]} or {move_by: [6 numbers]}");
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
  add_type<RobotCommand>("a robot motion: hold, move_to wMt or move_by tMt'", command_from_literal);
  add_type<CameraModel>("pin-hole intrinsics, distortion and camera pose wMc");
  add_type<Keypoints>("image keypoints with a response and named attributes");
}

Registry::~Registry() {
  // Node specs hold factories that live in plugin code: drop them first.
  nodes_.clear();
  types_.clear();
}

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

void Registry::add_spec(NodeSpec spec) {
  if (!spec.type().empty() && spec.make() && nodes_.count(spec.type()))
    throw RegistryError("node type '" + spec.type() + "' is registered twice");
  if (std::string why = contract_problem(spec); !why.empty()) throw RegistryError(why);
  std::string name = spec.type();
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

void Registry::load_plugin(const std::filesystem::path& library) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(library, ec);
  if (ec) canonical = library;
  if (std::find(plugin_paths_.begin(), plugin_paths_.end(), canonical) != plugin_paths_.end()) return;
  if (!std::filesystem::exists(canonical, ec))
    throw RegistryError("plugin '" + library.string() + "' does not exist");
  void* handle = ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw RegistryError("cannot load plugin '" + library.string() + "': " + ::dlerror());
  std::shared_ptr<void> owner(handle, [](void* h) { ::dlclose(h); });
  using Entry = int (*)(Registry*, int);
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, VISATEC_PLUGIN_ENTRY_NAME));
  if (!entry)
    throw RegistryError("'" + library.string() + "' is not a visatec plugin: it exports no " +
                        VISATEC_PLUGIN_ENTRY_NAME + " (write it with VISATEC_PLUGIN)");
  // A plugin that fails half-way has registered some types already; their
  // factories and parsers are code in the library, so they are taken out again
  // before the library is closed (a registry pointing into an unloaded library
  // crashes on the next lookup, or in its destructor).
  std::set<std::string, std::less<>> nodes_before, types_before;
  for (const auto& [name, spec] : nodes_) nodes_before.insert(name);
  for (const auto& [name, info] : types_) types_before.insert(name);
  auto roll_back = [&] {
    for (auto it = nodes_.begin(); it != nodes_.end();) it = nodes_before.count(it->first) ? std::next(it) : nodes_.erase(it);
    for (auto it = types_.begin(); it != types_.end();) it = types_before.count(it->first) ? std::next(it) : types_.erase(it);
  };
  int result = 0;
  struct LibraryScope {  // names the plugin in what it registers, even when it throws
    std::string& current;
    std::string saved;
    LibraryScope(std::string& c, std::string name) : current(c), saved(c) { current = std::move(name); }
    ~LibraryScope() { current = saved; }
  } scope(loading_library_, "plugin '" + library.string() + "'");
  try {
    result = entry(this, VISATEC_PLUGIN_ABI_VERSION);
  } catch (const std::exception& e) {
    roll_back();
    throw RegistryError("plugin '" + library.string() + "' failed to register: " + e.what());
  } catch (...) {
    roll_back();
    throw RegistryError("plugin '" + library.string() + "' failed to register: an unknown exception");
  }
  if (result != 0) {
    roll_back();
    throw RegistryError("plugin '" + library.string() + "' was built for plugin ABI " + std::to_string(result) +
                        ", this visatec has ABI " + std::to_string(VISATEC_PLUGIN_ABI_VERSION) + ": rebuild it");
  }
  plugin_paths_.push_back(canonical);
  plugin_handles_.push_back(std::move(owner));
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
