#pragma once
// The image area's node registrations, one per node file; register_image_nodes()
// calls them all.
#include "visatec/engine/registry.hpp"

namespace visatec::image {
void add_read_node(Registry& registry);
void add_write_node(Registry& registry);
void add_gaussian_blur_node(Registry& registry);
void add_sobel_node(Registry& registry);
void add_threshold_node(Registry& registry);
void add_mask_node(Registry& registry);
void add_convert_node(Registry& registry);
void add_capture_node(Registry& registry);
}  // namespace visatec::image
