#include "visatec/nodes/builtin_nodes.hpp"

#include "visatec/classify/classify_nodes.hpp"
#include "visatec/demonstrator/demonstrator_nodes.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/features/features_nodes.hpp"
#include "visatec/fusion/fusion_nodes.hpp"
#include "visatec/calib/calib_nodes.hpp"
#include "visatec/camera/camera_nodes.hpp"
#include "visatec/image/image_nodes.hpp"
#include "visatec/knowledge/knowledge_nodes.hpp"
#include "visatec/robot/robot_nodes.hpp"
#include "visatec/pose/pose_nodes.hpp"
#include "visatec/servo/servo_nodes.hpp"
#include "visatec/silhouette/silhouette_nodes.hpp"

namespace visatec {

void register_builtin_nodes(Registry& registry) {
  register_image_nodes(registry);
  register_features_nodes(registry);
  register_camera_nodes(registry);
  register_calib_nodes(registry);
  register_robot_nodes(registry);
  register_pose_nodes(registry);
  register_fusion_nodes(registry);
  register_servo_nodes(registry);
  register_demonstrator_nodes(registry);
  register_classify_nodes(registry);
  register_knowledge_nodes(registry);
  register_silhouette_nodes(registry);
}

}  // namespace visatec
