#pragma once
// SimError: everything the virtual camera can fail on (no povray, a failing
// render, a bad scene path), with a message naming the place and the cause.
#include <stdexcept>

namespace visatec::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace visatec::sim
