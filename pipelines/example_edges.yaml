# The seed's Program 1 (section 5.3): a Sobel filter and a masking filter joined
# by an image channel. Reads the sample images, smooths them, takes the
# horizontal Sobel derivative and keeps it where the original is bright.
#   visatec run pipelines/example_edges.yaml [--set output=/tmp/edges] [--trace edges.json]
graph: edges
description: Blur, Sobel and mask over the sample images (seed Program 1)
params:
  input: images/*.*
  output: ../build/output/edges
  sigma: 2.0
nodes:
  read:
    type: image.Read
    params: {path: "${input}", grayscale: true}
  blur:
    type: image.GaussianBlur
    params: {sigma: "${sigma}"}
    inputs: {image: read.image}
  sobel:
    type: image.Sobel
    params: {dx: 1, dy: 0, ksize: 3}
    inputs: {image: blur.image}
  magnitude:
    type: image.Convert
    params: {to: u8, scale: 2.0}
    inputs: {image: sobel.image}
  bright:
    type: image.Threshold
    params: {threshold: 40}
    inputs: {image: read.image}
  mask:
    type: image.Mask
    inputs:
      image: magnitude.image
      mask: {from: bright.mask}
  write:
    type: image.Write
    params: {path: "${output}/edges_{tick:03}.png"}
    inputs: {image: mask.image}
