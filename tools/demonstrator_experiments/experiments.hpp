#pragma once
// The two experiments of visatec-demonstrator-experiments (main.cpp parses
// the command line): `runs` (runs.cpp) and `noise` (noise.cpp).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace visatec::experiments {

inline constexpr double kDegree = M_PI / 180.0;

struct RunsSettings {
  std::string object = "power_socket";  // knowledge::sim_objects(): the graph's `object`
  std::filesystem::path output;
  std::filesystem::path visatec;      // the visatec program
  std::filesystem::path pipeline;     // pipelines/demonstrator.yaml
  std::filesystem::path knowledge;    // the folder of the knowledge bases
  std::vector<std::string> configurations;  // names of configurations(); empty: all
  int runs = 10;
  int single_runs = -1;  // runs of tensor, log_polar, two_d and all (no history); -1: runs
  int jobs = 4;
  std::uint64_t seed = 1;
  int iterations_per_state = 7;
  int max_iterations = 60;
  std::int64_t corrupt_from = 10;
  double corrupt_rotation_deg = 20.0;
  bool random_object = false;
  std::vector<std::string> extra_settings;  // NAME=VALUE, handed to every run's `visatec run --set`
  // The search plane's (and the starts') tool height; NAN: object_setup()'s.
  double reference_height = NAN;
  // The robot's rotation limit per move (the graph's is 0.8 rad): the
  // supervisor's first search move turns the tool to its standard orientation
  // in one step, which a start turned further than the limit never gets.
  double max_step_rotation = 3.15;
};

struct NoiseSettings {
  std::filesystem::path output;
  std::filesystem::path knowledge;  // a knowledge base with its optimal view
  int images = 40;
  double sigma = 1.0;  // grey levels (variance sigma^2)
  std::uint64_t seed = 1;
  double offset_deg = 5.0;  // the camera's view beside the optimal view, theta and phi
  double roll_deg = 10.0;
  double rotation_bandwidth_deg = 5.0;  // fusion.MultiCue's rotation_bandwidth (its default: 5 deg)
};

// What an object's runs set beyond the graph's defaults: the search plane's
// height and the `visatec run --set` settings of its training and its robot
// (README.md, "The milk carton").
struct ObjectSetup {
  double reference_height = 0.45;
  std::vector<std::string> settings;  // NAME=VALUE
};
// Throws std::invalid_argument for a name that is no sim object.
ObjectSetup object_setup(const std::string& object);

// A configuration of the demonstrator: which fusion inputs it leaves out,
// history or not, and whether one estimator is made to fail.
struct Configuration {
  std::string name;
  std::string title;
  std::string ignore_cues;
  int history_views = 5;
  std::string corrupt_cue;
};
std::vector<Configuration> configurations();

int run_demonstrator_experiments(const RunsSettings& settings);
int run_noise_experiment(const NoiseSettings& settings);

// Formatting and statistics shared by both.
std::string fixed(double value, int digits);
double mean(const std::vector<double>& values);
double standard_deviation(const std::vector<double>& values);
double maximum(const std::vector<double>& values);

}  // namespace visatec::experiments
