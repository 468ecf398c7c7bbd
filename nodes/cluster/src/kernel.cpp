#include "visatec/cluster/kernel.hpp"

namespace visatec::cluster {

std::string_view kernel_name(Kernel kernel) {
  switch (kernel) {
    case Kernel::flat: return "flat";
    case Kernel::epanechnikov: return "epanechnikov";
    case Kernel::gaussian: return "gaussian";
  }
  return "unknown";
}

}  // namespace visatec::cluster
