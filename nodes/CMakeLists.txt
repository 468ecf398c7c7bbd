# Node areas, one naming rule (nodes/README.md): area A keeps its algorithms in
# visatec_A (no engine) and its node adapters in visatec_A_nodes, which offers
# register_A_nodes(Registry&) in visatec/A/A_nodes.hpp and builds as module
# A.so; node type A.TypeName lives in nodes/A/src/type_name_node.cpp.
# visatec_builtin_nodes registers every area in-process.
add_subdirectory(plot)
add_subdirectory(image)
add_subdirectory(features)
add_subdirectory(cluster)
add_subdirectory(camera)
add_subdirectory(calib)
add_subdirectory(robot)
add_subdirectory(knowledge)
add_subdirectory(pose)
add_subdirectory(silhouette)
add_subdirectory(fusion)
add_subdirectory(servo)
add_subdirectory(demonstrator)
add_subdirectory(classify)
add_subdirectory(sample_plugin)

visatec_library(visatec_builtin_nodes SOURCES builtin_nodes.cpp
  PUBLIC_DEPS visatec_engine
  PRIVATE_DEPS visatec_image_nodes visatec_features_nodes visatec_camera_nodes visatec_calib_nodes visatec_robot_nodes
    visatec_pose_nodes visatec_fusion_nodes visatec_servo_nodes visatec_demonstrator_nodes visatec_classify_nodes visatec_knowledge_nodes visatec_silhouette_nodes)
target_include_directories(visatec_builtin_nodes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES include/visatec/nodes/builtin_nodes.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/visatec/nodes)

# The same areas as loadable modules with manifests, for the `visatec` program
# (engine/README.md, "Modules and manifests").
include(VisatecModule)
visatec_add_module(image)
visatec_add_module(features)
visatec_add_module(camera)
visatec_add_module(calib)
visatec_add_module(robot)
visatec_add_module(pose)
visatec_add_module(fusion)
visatec_add_module(servo)
visatec_add_module(demonstrator)
visatec_add_module(classify)
visatec_add_module(knowledge)
visatec_add_module(silhouette)
