#include "image_nodes.hpp"
#include "visatec/image/image_nodes.hpp"

namespace visatec {

void register_image_nodes(Registry& registry) {
  image::add_read_node(registry);
  image::add_write_node(registry);
  image::add_gaussian_blur_node(registry);
  image::add_sobel_node(registry);
  image::add_threshold_node(registry);
  image::add_mask_node(registry);
  image::add_convert_node(registry);
  image::add_capture_node(registry);
}

}  // namespace visatec
