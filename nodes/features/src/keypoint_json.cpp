#include "visatec/features/keypoint_json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace visatec::features {
namespace {
nlohmann::ordered_json number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}
double read_number(const nlohmann::ordered_json& value, const std::string& where) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number()) throw std::runtime_error(where + " is not a number");
  return value.get<double>();
}
}  // namespace

std::string keypoints_to_json(std::int64_t tick, const Keypoints& keypoints) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Keypoint& k : keypoints) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::object();
    entry["x"] = number(k.position.x);
    entry["y"] = number(k.position.y);
    entry["response"] = number(k.response);
    for (const auto& [name, value] : k.attributes) entry[name] = number(value);
    list.push_back(std::move(entry));
  }
  nlohmann::ordered_json document = {{"tick", tick}, {"keypoints", std::move(list)}};
  return document.dump(1);
}

void write_keypoints_json(const std::filesystem::path& path, std::int64_t tick, const Keypoints& keypoints) {
  std::error_code error;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), error);
    if (error)
      throw std::runtime_error("keypoints JSON '" + path.string() + "': cannot create its folder: " + error.message());
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error("keypoints JSON '" + path.string() + "': cannot open for writing");
  out << keypoints_to_json(tick, keypoints) << '\n';
  out.close();
  if (!out) throw std::runtime_error("keypoints JSON '" + path.string() + "': write failed");
}

Keypoints read_keypoints_json(const std::filesystem::path& path, std::int64_t* tick) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("keypoints JSON '" + path.string() + "': cannot open");
  const std::string where = "keypoints JSON '" + path.string() + "'";
  nlohmann::ordered_json document;
  try {
    document = nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::ordered_json::exception& e) {
    throw std::runtime_error(where + ": malformed: " + e.what());
  }
  if (!document.is_object() || !document.contains("keypoints") || !document["keypoints"].is_array())
    throw std::runtime_error(where + ": no \"keypoints\" array");
  if (tick) {
    if (!document.contains("tick") || !document["tick"].is_number_integer())
      throw std::runtime_error(where + ": no integer \"tick\"");
    *tick = document["tick"].get<std::int64_t>();
  }
  Keypoints keypoints;
  std::size_t index = 0;
  for (const auto& entry : document["keypoints"]) {
    const std::string at = where + " keypoint " + std::to_string(index++);
    if (!entry.is_object() || !entry.contains("x") || !entry.contains("y") || !entry.contains("response"))
      throw std::runtime_error(at + ": needs x, y and response");
    Keypoint k;
    k.position = {read_number(entry["x"], at + " x"), read_number(entry["y"], at + " y")};
    k.response = read_number(entry["response"], at + " response");
    for (const auto& [name, value] : entry.items())
      if (name != "x" && name != "y" && name != "response")
        k.attributes.emplace_back(name, read_number(value, at + " " + name));
    keypoints.push_back(std::move(k));
  }
  return keypoints;
}

}  // namespace visatec::features
