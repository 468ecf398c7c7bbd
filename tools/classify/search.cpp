#include <cstdio>

#include "experiments.hpp"

namespace visatec::classify::experiments {

void Progress::operator()(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "[%7.1f s] %s\n", s, line.c_str());
  std::fflush(stderr);
}

std::vector<int> hidden_schedule(int maximum) {
  std::vector<int> sizes;
  for (int h = 1; h <= maximum; h += h < 12 ? 1 : h < 30 ? 2 : h < 100 ? 5 : 10) sizes.push_back(h);
  if (sizes.back() != maximum) sizes.push_back(maximum);
  return sizes;
}

ClassifierOptions search_options(ModelKind network, const Settings& settings) {
  ClassifierOptions o;
  o.network = network;
  o.mlhp_output = NeuronKind::Hypersphere;
  o.optimizer = Optimizer::LevenbergMarquardt;
  o.iterations = settings.iterations;
  o.restarts = settings.restarts;
  o.stop_when_correct = true;
  // Both coordinates (spirals) or all projections (PCA) share one unit.
  o.scaling = ScalingKind::Centre;
  o.seed = settings.seed;
  return o;
}

std::string format_fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

SearchResult fewest_hidden(const std::string& topic, const std::string& name, const Dataset& training,
                           ClassifierOptions base, const std::vector<int>& sizes, Progress& progress) {
  SearchResult result;
  result.name = name;
  result.classifier_errors = -1;
  for (const int h : sizes) {
    if (h > training.size() && base.network == ModelKind::Rbf) break;
    base.hidden = h;
    const auto t0 = std::chrono::steady_clock::now();
    ClassifierTraining report;
    Classifier c = train_classifier(training, base, &report);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.steps.push_back({h, report.training_errors, seconds});
    progress(topic + " " + name + ": " + std::to_string(h) + " hidden, " + std::to_string(report.training_errors) +
             " training errors (restart " + std::to_string(report.restart + 1) + ", " + format_fixed(seconds, 1) +
             " s)");
    if (result.classifier_errors < 0 || report.training_errors < result.classifier_errors) {
      result.classifier = std::move(c);
      result.classifier_errors = report.training_errors;
    }
    if (report.training_errors == 0) {
      result.fewest = h;
      break;
    }
  }
  return result;
}

}  // namespace visatec::classify::experiments
