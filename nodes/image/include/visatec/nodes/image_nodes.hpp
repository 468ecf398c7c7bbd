#pragma once
// Image I/O and filtering nodes: image.Read, image.Write, image.GaussianBlur,
// image.Sobel, image.Mask, image.Convert.
namespace visatec {
class Registry;
void register_image_nodes(Registry& registry);
}  // namespace visatec
