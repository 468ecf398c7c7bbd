# visatec-robot-soak: servo_center.yaml against `visatec robotd` over TCP and a
# pty with random link faults, checked after every run (README "Hardening").
# Out of CI; tests/pipelines runs a short soak.
add_executable(visatec-robot-soak main.cpp soak_checks.cpp)
# visatec_formats for visatec/engine/sanitizers.hpp only.
target_link_libraries(visatec-robot-soak PRIVATE visatec_support visatec_formats CLI11::CLI11 Eigen3::Eigen)
target_compile_definitions(visatec-robot-soak PRIVATE VISATEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(visatec-robot-soak PRIVATE -Wall -Wextra -Wpedantic)
add_dependencies(visatec-robot-soak visatec)
