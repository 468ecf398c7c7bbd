#pragma once
// The seed's hypersphere-neuron experiments (report 3.1.4): what they share.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "visatec/classify/classifier.hpp"

namespace visatec::classify::experiments {

struct Settings {
  std::filesystem::path output;
  std::filesystem::path iris_csv;
  std::filesystem::path scenes;  // sim/scenes
  std::filesystem::path povray = "povray";
  std::uint64_t seed = 1;
  int splits = 20;           // Iris: random splits
  std::uint64_t fixed_split = 1;  // Iris: the split reported alone
  ScalingKind iris_scaling = ScalingKind::Centre;
  int restarts = 100;        // hidden-neuron searches: initialisations per size
  int iterations = 2000;     // hidden-neuron searches: Levenberg-Marquardt iterations per initialisation
  int max_hidden = 200;      // hidden-neuron searches: the largest size tried (RBF)
  int max_hidden_trained = 40;  // the same for MLHP and MLP, whose training is slower
  int render_size = 128;     // object views: pixels
  // objects: whose principal components, each in turn (0 socket, 1 motor housing, 2 milk carton)
  std::vector<int> pca_objects = {0, 1, 2};
  bool seed_sizes = true;    // also train the seed's sizes for the figures
};

// Progress on stderr, one line per step, safe from several threads.
class Progress {
 public:
  void operator()(const std::string& line);

 private:
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The sizes a hidden-neuron search tries: every size up to 12, then coarser.
std::vector<int> hidden_schedule(int maximum);

struct SearchStep {
  int hidden = 0;
  int training_errors = 0;
  double seconds = 0.0;
};

struct SearchResult {
  std::string name;           // "MLHP", ...
  int fewest = -1;            // the first size with no training error; -1: none up to the maximum
  Classifier classifier;      // at `fewest`, else the size with the fewest errors
  int classifier_errors = 0;  // its training errors
  std::vector<SearchStep> steps;
};

// Trains `base` at each size of `sizes` in turn until one classifies every
// training sample correctly.
// `topic` prefixes the progress lines.
SearchResult fewest_hidden(const std::string& topic, const std::string& name, const Dataset& training,
                           ClassifierOptions base, const std::vector<int>& sizes, Progress& progress);

// The options of the searches: Levenberg-Marquardt, `restarts` initialisations
// per size, stopping at the first that is right on all training samples.
ClassifierOptions search_options(ModelKind network, const Settings& settings);

std::string format_fixed(double value, int digits);

// Each writes its PNGs under settings.output and returns its Markdown section.
std::string run_iris(const Settings& settings, Progress& progress);
std::string run_spirals(const Settings& settings, Progress& progress);
std::string run_objects(const Settings& settings, Progress& progress);

}  // namespace visatec::classify::experiments
