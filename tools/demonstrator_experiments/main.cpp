// visatec-demonstrator-experiments: the demonstrator's experiments (seed
// 6.4.4, figs. 6.18-6.21) and the noise experiment of multi-cue integration
// (seed 4.5.1-4.5.3, figs. 4.17, 4.19, 4.21). See README.md beside this file.
#include <algorithm>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "experiments.hpp"
#include "visatec/knowledge/sim_objects.hpp"

namespace fs = std::filesystem;
using namespace visatec::experiments;

namespace visatec::experiments {

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / double(v.size());
}

double standard_deviation(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

double maximum(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

}  // namespace visatec::experiments

int main(int argc, char** argv) {
  CLI::App app{"The demonstrator's experiments (seed 6.4.4) and the noise experiment of multi-cue integration (4.5)"};
  app.require_subcommand(1);
  const fs::path source = VISATEC_SOURCE_DIR, binary = VISATEC_BINARY_DIR;

  RunsSettings runs;
  runs.output = binary / "experiments" / "demonstrator";
  runs.visatec = binary / "bin" / "visatec";
  runs.pipeline = source / "pipelines" / "demonstrator.yaml";
  runs.knowledge = binary / "knowledge";
  std::string configurations_text;
  CLI::App* r = app.add_subcommand("runs", "random starts x configurations through `visatec run` (figs. 6.18-6.21)");
  std::vector<std::string> objects;
  for (const auto& o : visatec::knowledge::sim_objects()) objects.push_back(o.name);
  r->add_option("--object", runs.object,
                "the sim object (the graph's `object`; milk_carton: its training grid, search plane and robot box, "
                "README.md)")
      ->check(CLI::IsMember(objects))
      ->capture_default_str();
  r->add_option("--reference-height", runs.reference_height,
                "the search plane's and the starts' tool height, metres (default: the object's, 0.45 or the carton's 0.86)")
      ->check(CLI::Range(0.05, 2.0));
  r->add_option("-o,--output", runs.output, "output folder")->capture_default_str();
  r->add_option("--visatec", runs.visatec, "the visatec program")->check(CLI::ExistingFile)->capture_default_str();
  r->add_option("--pipeline", runs.pipeline, "the demonstrator graph")->check(CLI::ExistingFile)->capture_default_str();
  r->add_option("--knowledge", runs.knowledge, "folder of the knowledge bases (trained by the first run if missing)")
      ->capture_default_str();
  r->add_option("--configurations", configurations_text,
                "comma-separated: tensor, log_polar, two_d, all, all_history, all_history_failing (default: all six)");
  r->add_option("--runs", runs.runs, "random starts per configuration")->check(CLI::Range(1, 1000))->capture_default_str();
  r->add_option("--single-runs", runs.single_runs,
                "starts of the comparisons tensor, log_polar, two_d and all (the first of the same starts; default: --runs)")
      ->check(CLI::Range(0, 1000));
  r->add_option("-j,--jobs", runs.jobs, "demonstrator runs at once")->check(CLI::Range(1, 64))->capture_default_str();
  r->add_option("--seed", runs.seed, "seed of the random starts")->capture_default_str();
  r->add_option("--iterations-per-state", runs.iterations_per_state, "the supervisor's protocol (seed 6.2.4: 7)")
      ->check(CLI::Range(0, 100))->capture_default_str();
  r->add_option("--max-iterations", runs.max_iterations, "a run ends after this many iterations")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  r->add_option("--corrupt-from", runs.corrupt_from, "all_history_failing: the tick the tensor estimator turns wrong")
      ->check(CLI::Range(0, 10000))->capture_default_str();
  r->add_option("--max-step-rotation", runs.max_step_rotation,
                "robot.max_step_rotation, rad (the graph's 0.8 refuses the first search move of a start turned further)")
      ->check(CLI::Range(0.01, 3.2))
      ->capture_default_str();
  r->add_option("--corrupt-rotation", runs.corrupt_rotation_deg,
                "all_history_failing: how far the tensor estimator's rotations are turned, deg")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  r->add_flag("--random-object", runs.random_object, "a random object placement per run (default: the graph's fixed one)");
  r->add_option("--set", runs.extra_settings, "NAME=VALUE for every run's `visatec run --set` (after the tool's own)");

  NoiseSettings noise;
  noise.output = binary / "experiments" / "noise";
  noise.knowledge = binary / "knowledge" / "power_socket";
  CLI::App* n = app.add_subcommand("noise", "40 noisy images from one camera pose: single, multi-cue, history (4.5)");
  n->add_option("-o,--output", noise.output, "output folder")->capture_default_str();
  n->add_option("--knowledge", noise.knowledge, "the knowledge base (with its optimal view)")
      ->check(CLI::ExistingDirectory)->capture_default_str();
  n->add_option("--images", noise.images, "noisy images")->check(CLI::Range(1, 10000))->capture_default_str();
  n->add_option("--sigma", noise.sigma, "Gaussian pixel noise, grey levels (variance sigma^2)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str();
  n->add_option("--seed", noise.seed, "seed of the noise")->capture_default_str();
  n->add_option("--offset", noise.offset_deg, "the camera's view: theta and phi this far beside the optimal view, deg")
      ->check(CLI::Range(0.0, 30.0))->capture_default_str();
  n->add_option("--roll", noise.roll_deg, "the camera's roll, deg")->check(CLI::Range(-180.0, 180.0))->capture_default_str();
  n->add_option("--rotation-bandwidth", noise.rotation_bandwidth_deg,
                "the multi-cue mean-shift's rotation bandwidth, deg (fusion.MultiCue rotation_bandwidth), for "
                "between algorithms and history alike; at most fusion's 0.5 rad")
      ->check(CLI::Range(0.01, 28.0))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    if (r->parsed()) {
      std::stringstream names(configurations_text);
      for (std::string name; std::getline(names, name, ',');)
        if (!name.empty()) runs.configurations.push_back(name);
      return run_demonstrator_experiments(runs);
    }
    return run_noise_experiment(noise);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
