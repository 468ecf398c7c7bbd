// A plugin that fails half-way through registering: one node type and one
// value type go in, then a second registration of the node type throws. The
// registry must take both out again before the library is closed.
#include <string>

#include "visatec/engine/plugin.hpp"

namespace review_failing {

struct Token {
  std::string text;
};

class FirstNode : public visatec::Node {
 public:
  static visatec::NodeSpec spec() { return visatec::NodeSpec("review_failing.First", "registered before the failure"); }
  void process(visatec::ProcessContext&) override {}
};

}  // namespace review_failing

VISATEC_VALUE_TYPE(review_failing::Token, "review_failing_token");

VISATEC_PLUGIN(registry) {
  registry.add_type<review_failing::Token>("a token", [](const visatec::Literal& l) {
    return visatec::Value::make(review_failing::Token{l.as_string()});
  });
  registry.add<review_failing::FirstNode>();
  registry.add<review_failing::FirstNode>();  // throws RegistryError: registered twice
}
