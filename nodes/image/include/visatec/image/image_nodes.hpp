#pragma once
// Image I/O and filtering nodes:
//   image.Read          file, directory or glob -> one image per tick
//   image.Write         image -> file per tick (path pattern with {tick})
//   image.GaussianBlur  image -> image
//   image.Sobel         image -> float32 derivative
//   image.Threshold     image -> binary mask
//   image.Mask          image, mask -> image where mask != 0
//   image.Convert       image -> grey, float32 or 8-bit
//   image.Capture       camera device, video file, image pattern or URL -> frames
namespace visatec {
class Registry;
void register_image_nodes(Registry& registry);

}  // namespace visatec
