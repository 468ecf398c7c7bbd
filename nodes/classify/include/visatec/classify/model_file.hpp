#pragma once
// Classifier files: JSON with a format name and a version, the scaling, the
// output code, the names of the features and classes and the weights.
// Doubles are written with round-trip precision, so a loaded model predicts
// exactly what the saved one did.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "visatec/classify/classifier.hpp"

namespace visatec::classify {

inline constexpr const char* kModelFormat = "visatec-classifier";
inline constexpr int kModelVersion = 1;

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string model_to_json(const Classifier& classifier);
// Throws ModelError naming `source` and what is missing, of the wrong type
// or size, or of another format or version.
Classifier model_from_json(const std::string& text, const std::string& source = "<text>");

void save_model(const Classifier& classifier, const std::filesystem::path& file);
Classifier load_model(const std::filesystem::path& file);

}  // namespace visatec::classify
