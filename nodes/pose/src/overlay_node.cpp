// pose.Overlay: hypotheses drawn on the image (seed fig. 4.10).
#include "pose_nodes.hpp"
#include "visatec/engine/builtin_types.hpp"
#include "visatec/engine/registry.hpp"
#include "visatec/knowledge/hypothesis_overlay.hpp"

namespace visatec {
namespace {

struct OverlayNodeOptions {
  std::filesystem::path knowledge;
  int hypotheses = knowledge::HypothesisOverlayOptions{}.hypotheses;
  double edge_threshold = knowledge::HypothesisOverlayOptions{}.edge_threshold;

  knowledge::HypothesisOverlayOptions overlay() const { return {hypotheses, edge_threshold}; }

  template <class Schema>
  static void describe(Schema& s) {
    s.field("knowledge", &OverlayNodeOptions::knowledge, "the knowledge base whose training views are drawn")
        .required()
        .existing_path();
    s.field("hypotheses", &OverlayNodeOptions::hypotheses, "how many hypotheses to draw, best first").range(1, 100);
    s.field("edge_threshold", &OverlayNodeOptions::edge_threshold,
            "gradient norm of the training view that is drawn as an edge, grey levels per pixel")
        .range(0, 2000);
  }
};

class OverlayNode : public Node {
 public:
  static constexpr Input<cv::Mat> kImage{"image", "the view the hypotheses were estimated on"};
  static constexpr Input<ObjectHypotheses> kHypotheses{"hypotheses", "ranked hypotheses"};
  static constexpr Output<cv::Mat> kOverlay{"image", "BGR image with the closest training views' edges moved to the "
                                                     "hypotheses (white: the best)"};

  static NodeSpec spec() {
    return NodeSpec("pose.Overlay",
                    "Draws hypotheses as in the seed's fig. 4.10: the gradient edges of the training view closest to "
                    "each, turned, scaled and moved to its estimate, with rank and confidence.")
        .ports(kImage, kHypotheses, kOverlay)
        .options<OverlayNodeOptions>()
        .concurrent();
  }
  void open(const OpenContext& c) override {
    options_ = c.options<OverlayNodeOptions>();
    base_ = knowledge::read_knowledge_base(options_.knowledge);
  }
  void process(ProcessContext& c) override {
    kOverlay.send(c, knowledge::draw_hypotheses(kImage(c), kHypotheses(c), base_, options_.knowledge, options_.overlay()));
  }

 private:
  OverlayNodeOptions options_;
  knowledge::KnowledgeBase base_;
};

}  // namespace

void add_hypotheses_overlay_node(Registry& registry) { registry.add<OverlayNode>(); }

}  // namespace visatec
