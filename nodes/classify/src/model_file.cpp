#include "visatec/classify/model_file.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace visatec::classify {

namespace {

using nlohmann::json;

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

const char* neuron_name(NeuronKind k) { return k == NeuronKind::Hypersphere ? "hypersphere" : "perceptron"; }

// Reads with the path of what it reads, so that every error names the field.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw ModelError("model file '" + source_ + "': " + (where.empty() ? "" : where + ": ") + why);
  }
  const json& at(const json& j, const std::string& where, const char* key) const {
    if (!j.is_object()) fail(where, "is not an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(where.empty() ? key : where + "." + key, "is missing");
    return *it;
  }
  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "is not a string");
    return j.get<std::string>();
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "is not a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "is not finite");
    return v;
  }
  std::vector<std::string> strings(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "is not a list");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(string(j[i], where + "[" + std::to_string(i) + "]"));
    return out;
  }
  Eigen::VectorXd vector(const json& j, const std::string& where, Eigen::Index expected) const {
    if (!j.is_array()) fail(where, "is not a list");
    if (Eigen::Index(j.size()) != expected)
      fail(where, "has " + std::to_string(j.size()) + " numbers, expected " + std::to_string(expected));
    Eigen::VectorXd v(expected);
    for (Eigen::Index i = 0; i < expected; ++i) v(i) = number(j[std::size_t(i)], where + "[" + std::to_string(i) + "]");
    return v;
  }
  // rows < 0: any number of rows.
  Eigen::MatrixXd matrix(const json& j, const std::string& where, Eigen::Index rows, Eigen::Index cols) const {
    if (!j.is_array()) fail(where, "is not a list of rows");
    if (rows >= 0 && Eigen::Index(j.size()) != rows)
      fail(where, "has " + std::to_string(j.size()) + " rows, expected " + std::to_string(rows));
    if (j.empty()) fail(where, "has no rows");
    Eigen::MatrixXd m(Eigen::Index(j.size()), cols);
    for (std::size_t i = 0; i < j.size(); ++i)
      m.row(Eigen::Index(i)) = vector(j[i], where + "[" + std::to_string(i) + "]", cols).transpose();
    return m;
  }

 private:
  std::string source_;
};

}  // namespace

std::string model_to_json(const Classifier& c) {
  json j;
  j["format"] = kModelFormat;
  j["version"] = kModelVersion;
  j["model"] = to_string(c.model);
  j["features"] = c.feature_names;
  j["classes"] = c.class_names;
  j["code"] = c.code.kind() == CodeKind::OneHot ? "one_hot" : "binary";
  j["standardization"] = {{"mean", vector_json(c.scaling.mean.transpose())},
                          {"scale", vector_json(c.scaling.scale.transpose())}};
  if (c.model == ModelKind::Rbf) {
    j["rbf"] = {{"centres", matrix_json(c.rbf.centres)},
                {"widths", vector_json(c.rbf.widths)},
                {"weights", matrix_json(c.rbf.weights)}};
  } else {
    j["slope"] = c.network.slope;
    json layers = json::array();
    for (const Layer& l : c.network.layers)
      layers.push_back({{"neurons", neuron_name(l.kind)}, {"weights", matrix_json(l.weights)}});
    j["layers"] = std::move(layers);
  }
  return j.dump(1) + "\n";
}

Classifier model_from_json(const std::string& text, const std::string& source) {
  Reader r(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond double
    r.fail("", std::string("is not JSON (") + e.what() + ")");
  }
  const std::string format = r.string(r.at(j, "", "format"), "format");
  if (format != kModelFormat) r.fail("format", "is '" + format + "', expected '" + kModelFormat + "'");
  const json& version = r.at(j, "", "version");
  if (!version.is_number_integer()) r.fail("version", "is not an integer");
  if (version.get<long long>() != kModelVersion)
    r.fail("version", "is " + std::to_string(version.get<long long>()) + "; this build reads version " +
                          std::to_string(kModelVersion));
  Classifier c;
  const std::string model = r.string(r.at(j, "", "model"), "model");
  bool known = false;
  for (ModelKind k : {ModelKind::Slhp, ModelKind::Mlhp, ModelKind::Slp, ModelKind::Mlp, ModelKind::Rbf})
    if (model == to_string(k)) {
      c.model = k;
      known = true;
    }
  if (!known) r.fail("model", "'" + model + "' is not slhp, mlhp, slp, mlp or rbf");
  c.feature_names = r.strings(r.at(j, "", "features"), "features");
  c.class_names = r.strings(r.at(j, "", "classes"), "classes");
  if (c.feature_names.empty()) r.fail("features", "is empty");
  if (c.class_names.size() < 2) r.fail("classes", "names fewer than two classes");
  const std::string code = r.string(r.at(j, "", "code"), "code");
  if (code != "one_hot" && code != "binary") r.fail("code", "'" + code + "' is not one_hot or binary");
  c.code = OutputCode(code == "one_hot" ? CodeKind::OneHot : CodeKind::Binary, int(c.class_names.size()));
  const Eigen::Index n = Eigen::Index(c.feature_names.size());
  const json& s = r.at(j, "", "standardization");
  c.scaling.mean = r.vector(r.at(s, "standardization", "mean"), "standardization.mean", n).transpose();
  c.scaling.scale = r.vector(r.at(s, "standardization", "scale"), "standardization.scale", n).transpose();
  if (c.model == ModelKind::Rbf) {
    const json& b = r.at(j, "", "rbf");
    c.rbf.centres = r.matrix(r.at(b, "rbf", "centres"), "rbf.centres", -1, n);
    const Eigen::Index units = c.rbf.centres.rows();
    c.rbf.widths = r.vector(r.at(b, "rbf", "widths"), "rbf.widths", units);
    if ((c.rbf.widths.array() <= 0.0).any()) r.fail("rbf.widths", "has a width that is not positive");
    c.rbf.weights = r.matrix(r.at(b, "rbf", "weights"), "rbf.weights", c.code.outputs(), units + 1);
    return c;
  }
  c.network.slope = r.number(r.at(j, "", "slope"), "slope");
  if (c.network.slope <= 0.0) r.fail("slope", "is not positive");
  const json& layers = r.at(j, "", "layers");
  if (!layers.is_array() || layers.empty()) r.fail("layers", "is not a list of layers");
  const std::size_t expected_layers = single_layer(c.model) ? 1 : 2;
  if (layers.size() != expected_layers)
    r.fail("layers", "has " + std::to_string(layers.size()) + " layers, a " + model + " has " +
                         std::to_string(expected_layers));
  Eigen::Index inputs = n;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string where = "layers[" + std::to_string(l) + "]";
    Layer layer;
    const std::string kind = r.string(r.at(layers[l], where, "neurons"), where + ".neurons");
    if (kind == "hypersphere") layer.kind = NeuronKind::Hypersphere;
    else if (kind == "perceptron") layer.kind = NeuronKind::Perceptron;
    else r.fail(where + ".neurons", "'" + kind + "' is not hypersphere or perceptron");
    const bool last = l + 1 == layers.size();
    layer.weights = r.matrix(r.at(layers[l], where, "weights"), where + ".weights", last ? c.code.outputs() : -1,
                             embedded_size(layer.kind, inputs));
    inputs = layer.neurons();
    c.network.layers.push_back(std::move(layer));
  }
  return c;
}

void save_model(const Classifier& classifier, const std::filesystem::path& file) {
  const std::string text = model_to_json(classifier);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw ModelError("cannot write model file '" + file.string() + "'");
  out << text;
  if (!out) throw ModelError("cannot write model file '" + file.string() + "'");
}

Classifier load_model(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ModelError("cannot read model file '" + file.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return model_from_json(text.str(), file.string());
}

}  // namespace visatec::classify
