#pragma once
// Servo nodes: servo.SearchAndCenter (the supervisor's states 1 and 2) and
// servo.Log (CSV per run and a plot of the image error against the iteration).
namespace visatec {
class Registry;
void register_servo_nodes(Registry& registry);
}  // namespace visatec
