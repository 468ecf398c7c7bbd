# image.Capture over an image sequence, the one image node type the shipped
# pipelines do not use, into the image filters.
graph: image_capture
nodes:
  capture: {type: image.Capture, params: {source: "../../engine/data/images/frames_%d.png", grayscale: true}}
  blur: {type: image.GaussianBlur, params: {sigma: 1.5}, inputs: {image: capture.image}}
  sobel: {type: image.Sobel, params: {dx: 0, dy: 1, ksize: 5}, inputs: {image: blur.image}}
