// The demonstrator's experiments (seed 6.4.4): random start positions and
// roll angles x configurations, each run a `visatec run` child process, the
// runs' CSV files summed up into plots, summary.csv and results.md.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/Geometry>
#include <spdlog/spdlog.h>

#include "experiments.hpp"
#include "visatec/engine/formats/pose.hpp"
#include "visatec/engine/process.hpp"
#include "visatec/engine/progress_bar.hpp"
#include "visatec/knowledge/sim_objects.hpp"
#include "visatec/plot/plot.hpp"

namespace fs = std::filesystem;

namespace visatec::experiments {

std::vector<Configuration> configurations() {
  return {
      {"tensor", "Tensor", "estimates_2, in_plane", 1, ""},
      {"log_polar", "Log-polar", "estimates_1, in_plane", 1, ""},
      {"two_d", "2D", "estimates_1, estimates_2", 1, ""},
      {"all", "T+LP+2D", "", 1, ""},
      {"all_history", "T+LP+2D+history", "", 5, ""},
      {"all_history_failing", "T+LP+2D+history, tensor made to fail", "", 5, "estimates_1"},
  };
}

ObjectSetup object_setup(const std::string& object) {
  if (!knowledge::find_sim_object(object)) throw std::invalid_argument("'" + object + "' is no sim object");
  if (object != "milk_carton") return {};  // the graph's defaults: the power socket's setup (seed 4.2.3)
  // The carton (seed 6.4.4): 240 mm tall, its reference point at its base.
  // About 200 training views over the upper half-sphere (theta 0-72, phi
  // 0-348, 12 deg steps: 210), from 0.8 m and rolled 90 deg, so that the
  // whole box, its height along the image's width, stays in the 40 deg image
  // at every theta (13 px margin at least); the search plane as far above
  // it as the top training view (0.8 m and the mount's 0.06). The robot's
  // box widened so that the half-sphere of 0.8 m is reachable. Its outline:
  // the black cow spots are 3-8 grey levels on black velvet's 1-2, below the
  // triangle threshold (4), so where a spot meets the outline it cut a notch
  // into it; and the box's edges, 55-170 px long at 0.8 m, need the surface
  // model sampled twice as finely as the socket's (the full model: 288 phase
  // vectors).
  return {0.86,
          {"train_theta_to=72", "train_phi_to=348", "train_step=12", "train_distance=0.8", "train_roll=90",
           "robot.workspace_min=[-0.9, -0.9, 0.05]", "robot.workspace_max=[0.9, 0.9, 0.9]", "refined.threshold=2",
           "refined.grid=[576, 145]", "refined.levels=[5, 10, 20, 288]"}};
}

namespace {

// Where a run starts and, with --random-object, where the object lies.
struct Start {
  double x = 0, y = 0, yaw = 0;  // tool in the reference plane, yaw about the vertical
  double object_x = 0.08, object_y = -0.05, object_yaw = 0.4;  // the graph's defaults
  int seed = 1;                                                // the supervisor's search
};

struct Row {
  std::int64_t iteration = 0;
  std::string state;
  bool found = false;
  double position_mm = NAN, angular_deg = NAN, roll_deg = NAN;  // against the true object's optimal view
};

struct Run {
  const Configuration* configuration = nullptr;
  int index = 0;
  Start start;
  fs::path folder;
  int exit_code = -1;
  double seconds = 0;
  std::string error;
  std::vector<Row> rows;

  std::int64_t found_at() const {
    for (const Row& r : rows)
      if (r.found) return r.iteration;
    return -1;
  }
  const Row* last() const { return rows.empty() ? nullptr : &rows.back(); }
};

// The optimal view reached: the seed's measures, with room for the sim's
// 3D estimators (README.md): angular error below 2 deg and position below 20 mm.
constexpr double kOptimalAngularDeg = 2.0, kOptimalPositionMm = 20.0;
// Issue 11's goals for the final pose.
constexpr double kGoalAngularDeg = 0.3, kGoalRollDeg = 0.1;

bool at_optimal_view(const Run& run) {
  const Row* r = run.last();
  return run.exit_code == 0 && r && r->angular_deg < kOptimalAngularDeg && r->position_mm < kOptimalPositionMm;
}
bool meets_goal(const Run& run) {
  const Row* r = run.last();
  return run.exit_code == 0 && r && r->angular_deg <= kGoalAngularDeg && r->roll_deg <= kGoalRollDeg;
}

std::vector<Start> random_starts(std::uint64_t seed, int count, bool random_object) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> plane(-0.25, 0.25), turn(-M_PI, M_PI), place(-0.12, 0.12);
  std::vector<Start> starts;
  for (int i = 0; i < count; ++i) {
    Start s;
    s.x = plane(random);
    s.y = plane(random);
    s.yaw = turn(random);
    const double ox = place(random), oy = place(random), oyaw = turn(random);  // drawn either way: same tool starts
    if (random_object) s.object_x = ox, s.object_y = oy, s.object_yaw = oyaw;
    s.seed = i + 1;
    starts.push_back(s);
  }
  return starts;
}

// The tool looking straight down (Rx(pi), the graph's default start), turned by yaw about the world's vertical,
// at `height`.
std::string start_pose(const Start& s, double height) {
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  tool.linear() = (Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  tool.translation() = Eigen::Vector3d(s.x, s.y, height);
  const auto p = Pose::from_isometry(tool).to_array();
  char text[256];
  std::snprintf(text, sizeof text, "[%.9g, %.9g, %.9g, %.9g, %.9g, %.9g]", p[0], p[1], p[2], p[3], p[4], p[5]);
  return text;
}

double measured(const std::string& field) {
  if (field.empty()) return NAN;
  const double v = std::stod(field);
  return v < 0 ? NAN : v;  // -1: not measured
}

std::vector<Row> read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("'" + csv.string() + "' is empty");
  auto split = [](const std::string& text) {
    std::vector<std::string> fields;
    std::stringstream s(text);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (!text.empty() && text.back() == ',') fields.emplace_back();
    return fields;
  };
  const auto header = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error("'" + csv.string() + "' has no column '" + name + "'");
    return std::size_t(it - header.begin());
  };
  const std::size_t iteration = column("iteration"), state = column("state"), found = column("found"),
                    position = column("truth_position_error_mm"), angular = column("truth_angular_error_deg"),
                    roll = column("truth_roll_error_deg");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (f.size() < header.size()) continue;  // a row cut short by a failed run
    Row r;
    r.iteration = std::stoll(f[iteration]);
    r.state = f[state];
    r.found = f[found] == "1";
    r.position_mm = measured(f[position]);
    r.angular_deg = measured(f[angular]);
    r.roll_deg = measured(f[roll]);
    rows.push_back(r);
  }
  return rows;
}

void run_one(Run& run, const RunsSettings& s, const ObjectSetup& setup) {
  fs::create_directories(run.folder);
  const Configuration& c = *run.configuration;
  std::vector<std::string> argv = {s.visatec.string(), "run", s.pipeline.string()};
  auto set = [&argv](const std::string& name, const std::string& value) {
    argv.push_back("--set");
    argv.push_back(name + "=" + value);
  };
  set("object", s.object);
  set("knowledge", s.knowledge.string());
  set("output", run.folder.string());
  set("reference_height", fixed(setup.reference_height, 4));
  set("start", start_pose(run.start, setup.reference_height));
  set("seed", std::to_string(run.start.seed));
  set("object_x", fixed(run.start.object_x, 6));
  set("object_y", fixed(run.start.object_y, 6));
  set("object_yaw", fixed(run.start.object_yaw, 6));
  set("iterations_per_state", std::to_string(s.iterations_per_state));
  set("max_iterations", std::to_string(s.max_iterations));
  set("history_views", std::to_string(c.history_views));
  set("robot.max_step_rotation", fixed(s.max_step_rotation, 4));
  if (!c.ignore_cues.empty()) set("ignore_cues", c.ignore_cues);
  if (!c.corrupt_cue.empty()) {
    set("corrupt_cue", c.corrupt_cue);
    set("corrupt_from", std::to_string(s.corrupt_from));
    set("fused.corrupt_rotation_deg", fixed(s.corrupt_rotation_deg, 3));
  }
  for (const std::string& setting : setup.settings) argv.insert(argv.end(), {"--set", setting});
  for (const std::string& setting : s.extra_settings) argv.insert(argv.end(), {"--set", setting});
  ProcessOptions p;
  p.argv = argv;
  p.merge_stderr = true;
  p.check_exit_status = false;
  p.timeout = std::chrono::minutes(30);
  std::string command;
  for (const auto& a : argv) command += (command.empty() ? "" : " ") + (a.find_first_of(" [,") == std::string::npos ? a : "'" + a + "'");
  std::ofstream(run.folder / "command.txt") << command << "\n";
  try {
    ProcessResult result = run_process(p);
    // A render that povray could not start on a loaded machine is tried once more.
    if (result.exit_code != 0 && result.output.find("povray (") != std::string::npos) {
      spdlog::warn("{} run {}: povray failed, running it again", c.name, run.index);
      result = run_process(p);
    }
    run.exit_code = result.exit_code;
    run.seconds = result.wall_seconds;
    std::ofstream(run.folder / "log.txt") << result.output;
    if (result.exit_code != 0) run.error = output_tail(result.output, 300);
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  const fs::path csv = run.folder / "demonstrator.csv";
  if (fs::exists(csv)) run.rows = read_rows(csv);
}

// Mean over runs of `value` at each number of iterations since the object was first found.
plot::Series mean_since_found(const std::vector<const Run*>& runs, double Row::*value, const std::string& title) {
  std::map<std::int64_t, std::vector<double>> at;
  for (const Run* r : runs) {
    const std::int64_t found = r->found_at();
    if (found < 0) continue;
    for (const Row& row : r->rows)
      if (row.iteration >= found && std::isfinite(row.*value)) at[row.iteration - found].push_back(row.*value);
  }
  plot::Series series{title, {}, {}};
  for (const auto& [k, values] : at) series.x.push_back(double(k)), series.y.push_back(mean(values));
  return series;
}

plot::Series per_iteration(const Run& run, double Row::*value, const std::string& title, double factor = 1.0) {
  plot::Series series{title, {}, {}};
  for (const Row& row : run.rows)
    if (std::isfinite(row.*value)) series.x.push_back(double(row.iteration)), series.y.push_back(row.*value * factor);
  return series;
}

void plot_or_warn(const fs::path& file, const std::vector<plot::Series>& series, const plot::LinePlotOptions& o) {
  try {
    plot::write_line_plot(file, series, o);
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
}

}  // namespace

int run_demonstrator_experiments(const RunsSettings& s) {
  const std::vector<Configuration> all = configurations();
  std::vector<const Configuration*> chosen;
  if (s.configurations.empty())
    for (const auto& c : all) chosen.push_back(&c);
  for (const auto& name : s.configurations) {
    const auto it = std::find_if(all.begin(), all.end(), [&name](const Configuration& c) { return c.name == name; });
    if (it == all.end()) throw std::runtime_error("no configuration '" + name + "'");
    chosen.push_back(&*it);
  }
  ObjectSetup setup = object_setup(s.object);
  if (std::isfinite(s.reference_height)) setup.reference_height = s.reference_height;
  fs::create_directories(s.output);
  const std::vector<Start> starts = random_starts(s.seed, s.runs, s.random_object);
  std::vector<Run> runs;
  for (const Configuration* c : chosen) {
    const bool comparison = c->name.rfind("all_history", 0) != 0;
    const int count = comparison && s.single_runs >= 0 ? std::min(s.single_runs, s.runs) : s.runs;
    for (int i = 0; i < count; ++i) {
      Run r;
      r.configuration = c;
      r.index = i;
      r.start = starts[std::size_t(i)];
      char name[32];
      std::snprintf(name, sizeof name, "run_%02d", i);
      r.folder = fs::absolute(s.output / "runs" / c->name / name);
      runs.push_back(std::move(r));
    }
  }

  const auto begin = std::chrono::steady_clock::now();
  ProgressBar bar("demonstrator runs");
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  // The first run alone when the knowledge base is missing: its prepare: step trains it once.
  if (!fs::exists(s.knowledge / s.object / "knowledge.yaml") && !runs.empty()) {
    spdlog::info("no knowledge base of {} in '{}': the first run trains it", s.object, s.knowledge.string());
    run_one(runs[0], s, setup);
    next = 1;
    done = 1;
  }
  auto worker = [&] {
    for (std::size_t i; (i = next++) < runs.size();) {
      run_one(runs[i], s, setup);
      std::lock_guard lock(mutex);
      bar.update(++done, runs.size());
      if (runs[i].exit_code != 0)
        spdlog::warn("{} run {}: exit {}: {}", runs[i].configuration->name, runs[i].index, runs[i].exit_code, runs[i].error);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < s.jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  bar.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();

  // summary.csv: one row per run.
  std::ofstream summary(s.output / "summary.csv");
  summary << "configuration,run,start_x,start_y,start_yaw_deg,seed,object_x,object_y,object_yaw_deg,exit_code,seconds,"
             "iterations,found_at,final_state,final_position_error_mm,final_angular_error_deg,final_roll_error_deg,"
             "at_optimal_view,meets_goal\n";
  for (const Run& r : runs) {
    const Row* last = r.last();
    summary << r.configuration->name << "," << r.index << "," << fixed(r.start.x, 4) << "," << fixed(r.start.y, 4) << ","
            << fixed(r.start.yaw / kDegree, 2) << "," << r.start.seed << "," << fixed(r.start.object_x, 4) << ","
            << fixed(r.start.object_y, 4) << "," << fixed(r.start.object_yaw / kDegree, 2) << "," << r.exit_code << ","
            << fixed(r.seconds, 1) << "," << r.rows.size() << "," << r.found_at() << "," << (last ? last->state : "")
            << "," << (last ? fixed(last->position_mm, 2) : "") << "," << (last ? fixed(last->angular_deg, 3) : "") << ","
            << (last ? fixed(last->roll_deg, 4) : "") << "," << int(at_optimal_view(r)) << "," << int(meets_goal(r)) << "\n";
  }

  // Plots.
  auto runs_of = [&runs](const std::string& name) {
    std::vector<const Run*> out;
    for (const Run& r : runs)
      if (r.configuration->name == name) out.push_back(&r);
    return out;
  };
  const auto full = runs_of("all_history");
  if (!full.empty()) {
    std::vector<plot::Series> angular, roll;
    for (const Run* r : full) {
      angular.push_back(per_iteration(*r, &Row::angular_deg, "run " + std::to_string(r->index)));
      roll.push_back(per_iteration(*r, &Row::roll_deg, "run " + std::to_string(r->index)));
    }
    plot_or_warn(s.output / "fig_6_18_angular_error.png", angular,
                 {"T+LP+2D+history: angular error against the optimal view (fig. 6.18)", "iteration", "degrees", true});
    plot_or_warn(s.output / "fig_6_18_roll_error.png", roll,
                 {"T+LP+2D+history: roll error against the optimal view (fig. 6.18)", "iteration", "degrees", true});
  }
  struct Measure {
    double Row::*value;
    const char* file;
    const char* title;
    const char* unit;
  };
  for (const Measure& m : {Measure{&Row::angular_deg, "means_angular_error.png", "angular error", "degrees"},
                           Measure{&Row::position_mm, "means_position_error.png", "position error", "mm"},
                           Measure{&Row::roll_deg, "means_roll_error.png", "roll error", "degrees"}}) {
    std::vector<plot::Series> series;
    for (const Configuration* c : chosen) {
      plot::Series one = mean_since_found(runs_of(c->name), m.value, c->title);
      if (!one.x.empty()) series.push_back(std::move(one));
    }
    if (!series.empty())
      plot_or_warn(s.output / m.file, series,
                   {std::string("mean ") + m.title + " over the runs (figs. 6.19-6.21 top)",
                    "iterations since the object was found", m.unit, true});
  }
  const auto failing = runs_of("all_history_failing");
  if (!failing.empty()) {
    const Run& f = *failing.front();
    std::vector<plot::Series> series = {per_iteration(f, &Row::angular_deg, "angular error, deg"),
                                        per_iteration(f, &Row::roll_deg, "roll error, deg"),
                                        per_iteration(f, &Row::position_mm, "position error, cm", 0.1)};
    for (const Run* r : full)
      if (r->index == f.index) series.push_back(per_iteration(*r, &Row::angular_deg, "angular error, none failing, deg"));
    plot_or_warn(s.output / "failing_run.png", series,
                 {"run " + std::to_string(f.index) + ": the tensor estimator " + fixed(s.corrupt_rotation_deg, 0) +
                      " deg wrong from tick " + std::to_string(s.corrupt_from) + " (figs. 6.19-6.21 bottom)",
                  "iteration", "error", true});
  }

  // results.md
  std::ostringstream md;
  md << "# Demonstrator experiments\n\n" << s.object << ", reference plane " << fixed(setup.reference_height, 2)
     << " m; " << runs.size() << " runs (" << s.runs << " random starts, "
     << (s.single_runs >= 0 ? std::to_string(std::min(s.single_runs, s.runs)) : std::to_string(s.runs))
     << " for the comparisons without history; " << chosen.size() << " configurations), iterations_per_state " << s.iterations_per_state << ", max_iterations " << s.max_iterations
     << ", start seed " << s.seed << ", failing: tensor turned " << fixed(s.corrupt_rotation_deg, 1) << " deg from tick "
     << s.corrupt_from << ", robot.max_step_rotation " << fixed(s.max_step_rotation, 2) << " rad, " << s.jobs << " at once, " << fixed(wall / 60, 1) << " min.\n\n"
     << "Final errors against the true object's optimal view (mean / max over the runs that ended). At the optimal "
        "view: final angular error < "
     << kOptimalAngularDeg << " deg and position error < " << kOptimalPositionMm
     << " mm. Goal (issue 11): angular <= " << kGoalAngularDeg << " deg and roll <= " << kGoalRollDeg << " deg.\n\n"
     << "| configuration | runs ok | found | position mm | angular deg | roll deg | at optimal view | goal met |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const Configuration* c : chosen) {
    std::vector<double> position, angular, roll;
    int ok = 0, found = 0, optimal = 0, goal = 0, total = 0;
    for (const Run* r : runs_of(c->name)) {
      ++total;
      ok += r->exit_code == 0;
      found += r->found_at() >= 0;
      optimal += at_optimal_view(*r);
      goal += meets_goal(*r);
      if (const Row* last = r->last(); last && r->exit_code == 0 && r->found_at() >= 0) {
        if (std::isfinite(last->position_mm)) position.push_back(last->position_mm);
        if (std::isfinite(last->angular_deg)) angular.push_back(last->angular_deg);
        if (std::isfinite(last->roll_deg)) roll.push_back(last->roll_deg);
      }
    }
    md << "| " << c->title << " | " << ok << "/" << total << " | " << found << "/" << total << " | "
       << fixed(mean(position), 1) << " / " << fixed(maximum(position), 1) << " | " << fixed(mean(angular), 2) << " / "
       << fixed(maximum(angular), 2) << " | " << fixed(mean(roll), 3) << " / " << fixed(maximum(roll), 3) << " | "
       << optimal << "/" << total << " | " << goal << "/" << total << " |\n";
  }
  md << "\nPlots: fig_6_18_angular_error.png, fig_6_18_roll_error.png (T+LP+2D+history, every run), "
        "means_{angular,position,roll}_error.png (mean per configuration against the iterations since the object was "
        "found), failing_run.png (one run with the tensor estimator made to fail). Every run's CSV, command and log: "
        "runs/CONFIGURATION/run_NN/; one row per run: summary.csv.\n";
  std::ofstream(s.output / "results.md") << md.str();
  std::cout << md.str();
  return 0;
}

}  // namespace visatec::experiments
