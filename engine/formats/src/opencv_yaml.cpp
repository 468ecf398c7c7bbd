#include "visatec/engine/formats/opencv_yaml.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace visatec {

struct OpenCvYamlFile::Entries {
  YAML::Node root;
};

namespace {

template <class T>
T scalar(const OpenCvYamlFile& file, const YAML::Node& node, const std::string& key, const char* what) {
  if (!node.IsScalar()) file.fail(key, std::string("is not ") + what);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    file.fail(key, std::string("is not ") + what);
  }
}

}  // namespace

void OpenCvYamlFile::fail(const std::string& key, const std::string& why) const {
  throw std::runtime_error(source_ + ": not " + kind_ + ": " + (key.empty() ? "" : "'" + key + "' ") + why);
}

OpenCvYamlFile OpenCvYamlFile::read(const std::filesystem::path& file, const std::string& kind) {
  OpenCvYamlFile out;
  out.source_ = file.string();
  out.kind_ = kind;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(out.source_ + ": cannot be opened");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find('\0') != std::string::npos) out.fail("", "it holds a NUL byte");
  // OpenCV writes "%YAML:1.0", which is no YAML directive; a comment keeps the line numbers.
  if (text.rfind("%YAML:", 0) == 0) text.insert(0, "#");
  auto entries = std::make_shared<Entries>();
  try {
    entries->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    out.fail("", "not valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!entries->root.IsMap()) out.fail("", "no map of entries at its top level");
  out.entries_ = std::move(entries);
  return out;
}

bool OpenCvYamlFile::contains(const std::string& key) const {
  const YAML::Node& root = entries_->root;
  return bool(root[key]);
}

int OpenCvYamlFile::integer(const std::string& key) const {
  const YAML::Node node = entries_->root[key];
  if (!node) fail(key, "is missing");
  const auto value = scalar<std::int64_t>(*this, node, key, "a whole number");
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail(key, "is out of range");
  return int(value);
}

std::vector<double> OpenCvYamlFile::numbers(const std::string& key) const {
  const YAML::Node node = entries_->root[key];
  if (!node) fail(key, "is missing");
  if (!node.IsSequence()) fail(key, "is not a list of numbers");
  std::vector<double> out;
  out.reserve(node.size());
  for (const YAML::Node& x : node) out.push_back(scalar<double>(*this, x, key, "a list of numbers"));
  return out;
}

cv::Mat OpenCvYamlFile::matrix(const std::string& key, int max_elements) const {
  const YAML::Node node = entries_->root[key];
  if (!node) fail(key, "is missing");
  if (!node.IsMap()) fail(key, "is not a matrix (a map with rows, cols, dt and data)");
  for (const char* field : {"rows", "cols", "dt", "data"})
    if (!node[field]) fail(key, std::string("has no ") + field);
  const auto rows = scalar<std::int64_t>(*this, node["rows"], key + ".rows", "a whole number");
  const auto cols = scalar<std::int64_t>(*this, node["cols"], key + ".cols", "a whole number");
  const auto type = scalar<std::string>(*this, node["dt"], key + ".dt", "a type");
  if (type.size() != 1 || std::string("dfiswuc").find(type[0]) == std::string::npos)
    fail(key, "has dt '" + type + "': one channel of d, f, i, s, w, u or c is read");
  if (rows < 0 || cols < 0 || rows > max_elements || cols > max_elements || rows * cols > max_elements)
    fail(key, "is " + std::to_string(rows) + "x" + std::to_string(cols) + ", more than " +
                           std::to_string(max_elements) + " numbers or negative");
  const YAML::Node data = node["data"];
  if (!data.IsSequence() || std::int64_t(data.size()) != rows * cols)
    fail(key, "has data that is not " + std::to_string(rows * cols) + " numbers");
  cv::Mat out(int(rows), int(cols), CV_64F);
  for (int i = 0; i < out.rows * out.cols; ++i)
    out.at<double>(i / out.cols, i % out.cols) = scalar<double>(*this, data[std::size_t(i)], key + ".data", "numbers");
  return out;
}

bool is_opencv_yaml_file(const std::filesystem::path& file) {
  const std::string extension = file.extension().string();
  return extension != ".xml" && extension != ".json" && extension != ".gz";
}

}  // namespace visatec
