# Node libraries. Each keeps its algorithms usable without the engine and adds a
# register_<area>_nodes(Registry&) function; visatec_builtin_nodes calls them all.
add_subdirectory(plot)
add_subdirectory(image)
add_subdirectory(features)
add_subdirectory(camera)
add_subdirectory(calib)
add_subdirectory(robot)
add_subdirectory(pose)
add_subdirectory(servo)
add_subdirectory(classify)
add_subdirectory(knowledge)
add_subdirectory(sample_plugin)

visatec_library(visatec_builtin_nodes SOURCES builtin_nodes.cpp
  PUBLIC_DEPS visatec_engine
  PRIVATE_DEPS visatec_nodes_image visatec_features visatec_nodes_camera visatec_nodes_calib visatec_nodes_robot visatec_pose_nodes visatec_servo visatec_classify visatec_knowledge_nodes)
target_include_directories(visatec_builtin_nodes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES include/visatec/nodes/builtin_nodes.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/visatec/nodes)

# The same areas as loadable modules with manifests, for the `visatec` program
# (engine/README.md, "Modules and manifests").
include(VisatecModule)
visatec_add_module(image LIBRARY visatec_nodes_image)
visatec_add_module(features LIBRARY visatec_features REGISTER register_feature_nodes)
visatec_add_module(camera LIBRARY visatec_nodes_camera)
visatec_add_module(calib LIBRARY visatec_nodes_calib)
visatec_add_module(robot LIBRARY visatec_nodes_robot)
visatec_add_module(pose LIBRARY visatec_pose_nodes)
visatec_add_module(servo LIBRARY visatec_servo)
visatec_add_module(classify LIBRARY visatec_classify)
visatec_add_module(knowledge LIBRARY visatec_knowledge_nodes REGISTER register_knowledge_nodes)
