#pragma once
// Classifier nodes: classify.Train, classify.Predict.
namespace visatec {
class Registry;
void register_classify_nodes(Registry& registry);
}  // namespace visatec
