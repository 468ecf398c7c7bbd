#include "visatec/servo/servo_nodes.hpp"

#include <cstdio>
#include <fstream>

#include <spdlog/spdlog.h>

#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/plot.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/servo/search_and_center.hpp"

namespace visatec {

namespace {

class SearchAndCenterNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("servo.SearchAndCenter",
                    "The supervisor's states 1 and 2 (seed 6.1.3): semi-random search in the reference plane until "
                    "an object is found, then centring by moves in that plane. Ends the run when centred.")
        .input<RobotState>("state", "the robot after its last move")
        .input<pose::ObjectEstimate2D>("estimate", "the object in the image taken there")
        .input<CameraModel>("camera", "intrinsics and camera pose wMc of that image")
        .output<RobotCommand>("command", "the next move (feed it back to robot.Robot)")
        .output<servo::ServoStatus>("status", "iteration, state, tool pose, estimate and image error")
        .param("reference_height", 0.45, "height of the reference plane above the base, metres")
        .range(0.01, 5)
        .param("object_plane_z", 0.0, "height of the plane the objects lie on, metres")
        .param("down_rotation", std::vector<double>{M_PI, 0, 0}, "tool rotation vector looking straight down")
        .param("search_area", std::vector<double>{-0.3, 0.3, -0.3, 0.3}, "x_min, x_max, y_min, y_max, metres")
        .param("cells", int(4), "the search area is cut into cells x cells strata")
        .range(1, 100)
        .param("seed", int(1), "random seed of the search")
        .param("confidence_threshold", 0.5, "an estimate above it counts as a found object")
        .range(0, 1)
        .param("tolerance_pixels", 1.0, "centred when the object is this close to the principal point")
        .range(0, 1000)
        .param("gain", 1.0, "fraction of the computed centring move to make")
        .range(0.01, 2)
        .param("max_iterations", int(50), "end the run after this many iterations (0: no limit)")
        .minimum(0)
        .param("stop_when_centered", true, "end the run once centred")
        .param("follow_weak_estimates", true,
               "in the search, step towards an object seen with low confidence (cut by the border) instead of "
               "moving at random");
  }
  void open(const OpenContext& c) override {
    const auto& p = c.params();
    servo::SearchAndCenterOptions o;
    o.reference_height = p.get_float("reference_height");
    o.object_plane_z = p.get_float("object_plane_z");
    const auto& down = p.get_float_list("down_rotation");
    if (down.size() != 3) throw std::invalid_argument("down_rotation needs 3 numbers");
    o.down_rotation = {down[0], down[1], down[2]};
    const auto& area = p.get_float_list("search_area");
    if (area.size() != 4) throw std::invalid_argument("search_area needs 4 numbers: x_min, x_max, y_min, y_max");
    o.area = {area[0], area[1], area[2], area[3]};
    o.cells_x = o.cells_y = int(p.get_int("cells"));
    o.seed = std::uint64_t(p.get_int("seed"));
    o.confidence_threshold = p.get_float("confidence_threshold");
    o.tolerance_pixels = p.get_float("tolerance_pixels");
    o.gain = p.get_float("gain");
    o.follow_weak_estimates = p.get_bool("follow_weak_estimates");
    controller_.emplace(o);
    max_iterations_ = p.get_int("max_iterations");
    stop_when_centered_ = p.get_bool("stop_when_centered");
  }
  void process(ProcessContext& c) override {
    servo::ServoDecision d = controller_->step(c.input<RobotState>("state"),
                                               c.input<pose::ObjectEstimate2D>("estimate"),
                                               c.input<CameraModel>("camera"));
    const bool converged = d.status.converged;
    c.output("command", d.command);
    c.output("status", d.status);
    if ((converged && stop_when_centered_) || (max_iterations_ > 0 && c.tick() + 1 >= max_iterations_))
      c.request_stop();
  }

 private:
  std::optional<servo::SearchAndCenter> controller_;
  std::int64_t max_iterations_ = 50;
  bool stop_when_centered_ = true;
};

class ServoLogNode : public Node {
 public:
  static NodeSpec spec() {
    return NodeSpec("servo.Log",
                    "Writes one CSV row per iteration (flushed as it goes) and, at the end, a plot of the image "
                    "error against the iteration.")
        .input<servo::ServoStatus>("status", "from servo.SearchAndCenter")
        .required_param("csv", ParamType::String, "the CSV file; relative to the graph file")
        .param("plot", "", "PNG or SVG plot of the image error; empty: none");
  }
  void open(const OpenContext& c) override {
    csv_path_ = c.resolve_path(c.params().get_string("csv"));
    const std::string plot = c.params().get_string("plot");
    if (!plot.empty()) plot_path_ = c.resolve_path(plot);
    if (csv_path_.has_parent_path()) std::filesystem::create_directories(csv_path_.parent_path());
    csv_.open(csv_path_, std::ios::trunc);
    if (!csv_) throw std::runtime_error("cannot write '" + csv_path_.string() + "'");
    csv_ << "iteration,state,x,y,z,rx,ry,rz,found,u,v,angle,confidence,image_error\n";
  }
  void process(ProcessContext& c) override {
    const auto& s = c.input<servo::ServoStatus>("status");
    const auto p = s.wMt.to_array();
    char row[512];
    std::snprintf(row, sizeof row, "%lld,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6f,%.6f,%.6f,%.4f,%.6f\n",
                  static_cast<long long>(s.iteration), servo::to_string(s.state), p[0], p[1], p[2], p[3], p[4], p[5],
                  int(s.estimate.found), s.estimate.position.x, s.estimate.position.y, s.estimate.angle,
                  s.estimate.confidence, s.image_error);
    csv_ << row << std::flush;  // a crash later loses nothing written so far
    if (s.image_error >= 0) {
      errors_.x.push_back(double(s.iteration));
      errors_.y.push_back(std::max(s.image_error, 1e-3));
    }
    last_ = s;
  }
  void close() override {
    csv_.close();
    spdlog::info("servo log: {} ({} iterations, final state {}, image error {:.3f} px)", csv_path_.string(),
                 last_.iteration + 1, servo::to_string(last_.state), last_.image_error);
    if (plot_path_.empty()) return;
    errors_.title = "image error";
    PlotOptions options;
    options.title = "Centring: image error against iteration";
    options.x_label = "iteration";
    options.y_label = "distance to the principal point (px)";
    options.log_y = true;
    try {
      write_line_plot(plot_path_, {errors_}, options);
      spdlog::info("servo plot: {}", plot_path_.string());
    } catch (const std::exception& e) {
      spdlog::warn("{}", e.what());
    }
  }

 private:
  std::filesystem::path csv_path_, plot_path_;
  std::ofstream csv_;
  PlotSeries errors_;
  servo::ServoStatus last_;
};

}  // namespace

void register_servo_nodes(Registry& registry) {
  registry.add_type<servo::ServoStatus>("one servo iteration: state, tool pose, estimate, image error");
  registry.add<SearchAndCenterNode>();
  registry.add<ServoLogNode>();
}

}  // namespace visatec
