#pragma once
// Typed ports (after MediaPipe's api2): a node declares each port once, as a
// constant of its class, and the contract is built from those constants.
//
//   class BlurNode : public visatec::Node {
//    public:
//     static constexpr visatec::Input<cv::Mat> kImage{"image", "the image to blur"};
//     static constexpr visatec::Output<cv::Mat> kBlurred{"image", "the blurred image"};
//     static visatec::NodeSpec spec() {
//       return visatec::NodeSpec("image.Blur", "doc").ports(kImage, kBlurred);
//     }
//     void process(visatec::ProcessContext& c) override { kBlurred.send(c, blur(kImage(c))); }
//   };
//
// A port is identified by the address of its declaration: the context finds its
// index by comparing pointers over the node's few ports, never by name.
#include <memory>

#include "visatec/engine/value.hpp"

namespace visatec {

class ProcessContext;

namespace detail {
// What every port declaration shares; the address of a declaration is its key.
struct PortDeclaration {
  const char* name;
  const char* doc;
  constexpr PortDeclaration(const char* port_name, const char* port_doc) : name(port_name), doc(port_doc) {}
};
const Value& input_value(const ProcessContext& context, const void* key);
void output_value(ProcessContext& context, const void* key, Value value);
}  // namespace detail

// A required input: the node is skipped at a tick where it is empty.
template <class T>
struct Input : detail::PortDeclaration {
  using type = T;
  static constexpr bool optional = false;
  using detail::PortDeclaration::PortDeclaration;
  const T& operator()(const ProcessContext& context) const { return detail::input_value(context, this).template get<T>(); }
  std::shared_ptr<const T> shared(const ProcessContext& context) const {
    return detail::input_value(context, this).template shared<T>();
  }
};

// An input the graph may leave unconnected, or that may be empty at a tick.
template <class T>
struct OptionalInput : detail::PortDeclaration {
  using type = T;
  static constexpr bool optional = true;
  using detail::PortDeclaration::PortDeclaration;
  bool has(const ProcessContext& context) const { return !detail::input_value(context, this).empty(); }
  // nullptr when empty.
  const T* get(const ProcessContext& context) const {
    const Value& v = detail::input_value(context, this);
    return v.empty() ? nullptr : &v.template get<T>();
  }
  // Throws TypeError when empty: check has() first.
  const T& operator()(const ProcessContext& context) const { return detail::input_value(context, this).template get<T>(); }
};

// An input of any type (recorders, debug sinks).
struct AnyInput : detail::PortDeclaration {
  static constexpr bool optional = false;
  using detail::PortDeclaration::PortDeclaration;
  const Value& operator()(const ProcessContext& context) const { return detail::input_value(context, this); }
};

template <class T>
struct Output : detail::PortDeclaration {
  using type = T;
  using detail::PortDeclaration::PortDeclaration;
  void send(ProcessContext& context, T value) const {
    detail::output_value(context, this, Value::make<T>(std::move(value)));
  }
  // Passes on a value that is already shared (an input, say) without a copy.
  void share(ProcessContext& context, std::shared_ptr<const T> value) const {
    detail::output_value(context, this, Value::share<T>(std::move(value)));
  }
  void send_value(ProcessContext& context, Value value) const { detail::output_value(context, this, std::move(value)); }
};

}  // namespace visatec
