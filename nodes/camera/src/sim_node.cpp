// camera.Sim: the POV-Ray virtual camera on the robot's hand.
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "camera_nodes.hpp"
#include "visatec/calib/hand_eye.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/formats/camera_model.hpp"
#include "visatec/engine/formats/robot_state.hpp"
#include "visatec/engine/node.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/knowledge/sim_objects.hpp"
#include "visatec/sim/persistent_renderer.hpp"
#include "visatec/sim/render.hpp"
#include "visatec/sim/render_options.hpp"

namespace visatec {

namespace {

// "Name=1, Other=2.5" as declarations; `why` says what is wrong when it is not.
std::map<std::string, double> parse_declarations(const std::string& text, std::string& why) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  std::map<std::string, double> result;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    item = item.substr(first, item.find_last_not_of(" \t") + 1 - first);
    const auto equals = item.find('=');
    std::size_t used = 0;
    double value = 0;
    if (equals != std::string::npos) {
      try {
        value = std::stod(item.substr(equals + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
    }
    if (equals == std::string::npos || used == 0 || used != item.size() - equals - 1) {
      why = "'" + item + "' is not NAME=NUMBER";
      return {};
    }
    std::string name = item.substr(0, equals);
    name.erase(name.find_last_not_of(" \t") + 1);
    if (!std::regex_match(name, identifier)) {
      why = "'" + name + "' is not a POV-Ray identifier (letters, digits and _, not starting with a digit)";
      return {};
    }
    result[name] = value;
  }
  return result;
}

// Empty when POV-Ray can render with these intrinsics, else why not.
std::string check_intrinsics(const CameraModel& camera) {
  if (camera.width < 1 || camera.height < 1 || camera.width > 20000 || camera.height > 20000)
    return "image size " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
           " is outside 1..20000";
  const cv::Matx33d& K = camera.camera_matrix;
  if (!(K(0, 0) > 0 && K(1, 1) > 0) || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    return "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0";
  return "";
}

// Empty when `object` is empty or a sim object whose Object number the
// declarations do not set too, else why not.
std::string check_object(const std::string& object, const std::string& declarations) {
  if (object.empty()) return "";
  if (!knowledge::find_sim_object(object)) {
    std::string known;
    for (const auto& o : knowledge::sim_objects()) known += (known.empty() ? "" : ", ") + o.name;
    return "'" + object + "' is no sim object (known: " + known + ")";
  }
  std::string why;
  if (parse_declarations(declarations, why).count("Object"))
    return "names the object, and declarations sets Object too: give it once";
  return "";
}

struct SimCameraOptions {
  std::filesystem::path scene;
  std::array<double, 6> hand_eye{0, 0, 0, 0, 0, 0};
  std::filesystem::path hand_eye_file;
  std::filesystem::path camera_file;
  int width = 640;
  int height = 480;
  double fov_deg = 60.0;
  bool light_a = true;
  bool light_b = true;
  int antialias = 3;
  std::string declarations;
  std::string object;
  bool grayscale = false;
  std::string povray = "povray";
  bool persistent = true;

  template <class Schema>
  static void describe(Schema& s) {
    s.field("scene", &SimCameraOptions::scene, "POV-Ray scene file (no camera, no lights A/B)").required();
    s.field("hand_eye", &SimCameraOptions::hand_eye,
            "tMc, the camera in the tool [x, y, z, rx, ry, rz]: where the simulated camera is mounted");
    s.field("hand_eye_file", &SimCameraOptions::hand_eye_file,
            "a calib.HandEye result: its tMc gives the camera output's wMc, as a real cell knows its camera only "
            "from a calibration (the render keeps hand_eye, the true mount); empty: hand_eye for both");
    s.field("camera_file", &SimCameraOptions::camera_file,
            "OpenCV calibration YAML; empty: width, height and fov_deg");
    s.field("width", &SimCameraOptions::width, "image width, pixels (without camera_file)").range(1, 20000);
    s.field("height", &SimCameraOptions::height, "image height, pixels (without camera_file)").range(1, 20000);
    s.field("fov_deg", &SimCameraOptions::fov_deg, "horizontal field of view, degrees (without camera_file)")
        .range(0.01, 179);
    s.field("light_a", &SimCameraOptions::light_a, "light A on");
    s.field("light_b", &SimCameraOptions::light_b, "light B on");
    s.field("antialias", &SimCameraOptions::antialias, "antialiasing depth, 0: one ray a pixel").range(0, 9);
    s.field("declarations", &SimCameraOptions::declarations,
            "scene declarations \"Name=1, Other=2.5\" (e.g. Background=2, ObjectX=0.1)");
    s.field("object", &SimCameraOptions::object,
            "the sim object shown, by its knowledge-base name (power_socket, motor_housing, milk_carton): sets the "
            "scene's Object number (knowledge::sim_objects()); empty: the declarations' Object or the scene's own");
    s.field("grayscale", &SimCameraOptions::grayscale, "output a single-channel grey image (seed 6.3.2)");
    s.field("povray", &SimCameraOptions::povray, "the povray program (a name is looked up in PATH)");
    s.field("persistent", &SimCameraOptions::persistent,
            "keep povray running between views (sim::PersistentRenderer, the same images, faster); "
            "false: one povray process per view");

    s.rule("declarations", [](const SimCameraOptions& o) {
      std::string why;
      parse_declarations(o.declarations, why);
      return why;
    });
    s.rule("object", [](const SimCameraOptions& o) { return check_object(o.object, o.declarations); });
    // The calibration file gives the image size and focal lengths: a size or
    // field of view set beside it would be silently ignored.
    const SimCameraOptions defaults;
    s.rule("width", [defaults](const SimCameraOptions& o) -> std::string {
      return !o.camera_file.empty() && o.width != defaults.width ? "is not used with camera_file (the file gives it)"
                                                                 : "";
    });
    s.rule("height", [defaults](const SimCameraOptions& o) -> std::string {
      return !o.camera_file.empty() && o.height != defaults.height ? "is not used with camera_file (the file gives it)"
                                                                   : "";
    });
    s.rule("fov_deg", [defaults](const SimCameraOptions& o) -> std::string {
      return !o.camera_file.empty() && o.fov_deg != defaults.fov_deg
                 ? "is not used with camera_file (the file's focal lengths give it)"
                 : "";
    });
    s.rule("povray", [](const SimCameraOptions& o) -> std::string {
      return o.povray.empty() ? "names no program" : "";
    });
    s.check([](const SimCameraOptions& o, OptionsCheck& c) {
      std::error_code error;
      if (!std::filesystem::is_regular_file(o.scene, error))
        c.error("scene", "scene file " + o.scene.string() + " does not exist");
      else if (o.scene.string().find_first_of("\"\\\n") != std::string::npos)
        c.error("scene", "quotes, backslashes and newlines are not allowed in a POV-Ray path");
      if (!o.hand_eye_file.empty()) try {
          (void)calib::read_hand_eye(o.hand_eye_file);
        } catch (const std::exception& e) {
          c.error("hand_eye_file", e.what());
        }
      if (o.camera_file.empty()) return;
      try {
        const CameraModel camera = CameraModel::read(o.camera_file);
        if (std::string why = check_intrinsics(camera); !why.empty())
          c.error("camera_file", o.camera_file.string() + ": " + why);
      } catch (const std::exception& e) {
        c.error("camera_file", e.what());
      }
    });
  }

  CameraModel intrinsics() const {
    return camera_file.empty() ? CameraModel::from_fov(width, height, fov_deg * M_PI / 180.0)
                               : CameraModel::read(camera_file);
  }

  sim::RenderOptions render_options() const {
    sim::RenderOptions r;
    r.light_a.on = light_a;
    r.light_b.on = light_b;
    r.antialias_depth = antialias;
    r.povray = povray;
    std::string why;
    r.declarations = parse_declarations(declarations, why);
    if (const knowledge::SimObject* shown = object.empty() ? nullptr : knowledge::find_sim_object(object))
      r.declarations["Object"] = shown->id;
    return r;
  }
};

class SimNode : public Node {
 public:
  static constexpr Input<RobotState> kState{"state", "the robot state; its wMt is the tool in the world"};
  static constexpr Output<cv::Mat> kImage{"image", "the rendered view, 8-bit BGR (or grey)"};
  static constexpr Output<CameraModel> kCamera{"camera", "the intrinsics with wMc of this view"};

  static NodeSpec spec() {
    return NodeSpec("camera.Sim",
                    "The POV-Ray virtual camera on the robot's hand (seed 5.4, 6.3.2): renders `scene` from "
                    "wMc = state.wMt * hand_eye with pin-hole intrinsics (camera_file, or width/height/fov_deg).")
        .ports(kState, kImage, kCamera)
        .options<SimCameraOptions>()
        .concurrent();  // each render runs in its own process (persistent: one per concurrent view)
  }

  void open(const OpenContext& context) override {
    const auto& o = context.options<SimCameraOptions>();
    scene_ = o.scene;
    tMc_ = Pose::from_array(o.hand_eye);
    known_tMc_ = o.hand_eye_file.empty() ? tMc_ : calib::read_hand_eye(o.hand_eye_file);
    camera_ = o.intrinsics();
    render_ = o.render_options();
    grayscale_ = o.grayscale;
    persistent_ = o.persistent;
  }

  void process(ProcessContext& context) override {
    const Pose& wMt = kState(context).wMt;
    const Pose wMc_true = wMt * tMc_;
    cv::Mat image = persistent_ ? render_persistent(wMc_true) : sim::render(scene_, camera_, wMc_true, render_);
    CameraModel camera = camera_;
    camera.wMc = wMt * known_tMc_;
    if (grayscale_) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
    kImage.send(context, std::move(image));
    kCamera.send(context, std::move(camera));
  }

 private:
  // A running renderer per view in flight: taken from the idle ones (or a
  // new one) and given back after the view, also when it failed (its next
  // view starts a new povray).
  cv::Mat render_persistent(const Pose& wMc) {
    std::unique_ptr<sim::PersistentRenderer> renderer;
    {
      std::lock_guard lock(idle_mutex_);
      if (!idle_.empty()) {
        renderer = std::move(idle_.back());
        idle_.pop_back();
      }
    }
    if (!renderer) renderer = std::make_unique<sim::PersistentRenderer>(scene_, render_);
    struct GiveBack {
      SimNode& node;
      std::unique_ptr<sim::PersistentRenderer>& renderer;
      ~GiveBack() {
        std::lock_guard lock(node.idle_mutex_);
        node.idle_.push_back(std::move(renderer));
      }
    } give_back{*this, renderer};
    return renderer->render(camera_, wMc);
  }

  std::filesystem::path scene_;
  Pose tMc_;        // the true mount, for the render
  Pose known_tMc_;  // what the cell knows of it (hand_eye_file), for the camera output
  CameraModel camera_;
  sim::RenderOptions render_;
  bool grayscale_ = false;
  bool persistent_ = true;
  std::mutex idle_mutex_;
  std::vector<std::unique_ptr<sim::PersistentRenderer>> idle_;
};

}  // namespace

void add_sim_node(Registry& registry) { registry.add<SimNode>(); }

}  // namespace visatec
