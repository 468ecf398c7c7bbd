#include "visatec/pose/hypotheses_json.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace visatec::pose {

std::string hypotheses_json(std::int64_t tick, const ObjectHypotheses& hypotheses) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& h : hypotheses.ranked) {
    const auto p = h.cMo.to_array();
    list.push_back({{"object", h.object},
                    {"algorithm", h.algorithm},
                    {"cMo", {p[0], p[1], p[2], p[3], p[4], p[5]}},
                    {"theta", h.theta},
                    {"phi", h.phi},
                    {"alpha", h.alpha},
                    {"scale", h.scale},
                    {"u", h.u},
                    {"v", h.v},
                    {"confidence", h.confidence}});
  }
  nlohmann::ordered_json root;
  root["tick"] = tick;
  root["hypotheses"] = list;
  return root.dump(1) + "\n";
}

ObjectHypotheses hypotheses_from_json(const std::string& text, const std::string& source, std::int64_t* tick) {
  auto fail = [&source](const std::string& why) { throw std::runtime_error("hypotheses file '" + source + "': " + why); };
  ObjectHypotheses out;
  try {
    const auto root = nlohmann::json::parse(text);
    if (tick) {
      // A float read as an integer is undefined behaviour in nlohmann's get<>() when out of range.
      if (!root.at("tick").is_number_integer()) fail("tick is not a whole number");
      *tick = root.at("tick").get<std::int64_t>();
    }
    for (const auto& h : root.at("hypotheses")) {
      ObjectHypothesis o;
      o.object = h.at("object").get<std::string>();
      o.algorithm = h.at("algorithm").get<std::string>();
      const auto p = h.at("cMo").get<std::vector<double>>();
      if (p.size() != 6) fail("cMo is not 6 numbers");
      o.cMo = Pose::from_array({p[0], p[1], p[2], p[3], p[4], p[5]});
      o.theta = h.at("theta").get<double>();
      o.phi = h.at("phi").get<double>();
      o.alpha = h.at("alpha").get<double>();
      o.scale = h.at("scale").get<double>();
      o.u = h.at("u").get<double>();
      o.v = h.at("v").get<double>();
      o.confidence = h.at("confidence").get<double>();
      out.ranked.push_back(std::move(o));
    }
  } catch (const nlohmann::json::exception& e) {
    fail(e.what());
  }
  return out;
}

}  // namespace visatec::pose
