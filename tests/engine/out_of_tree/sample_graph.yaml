graph: sample_plugin
params:
  input: ../../../pipelines/images/blox.jpg
  output: out
nodes:
  read:
    type: image.Read
    params: {path: "${input}", grayscale: true}
  invert:
    type: sample.Invert
    inputs: {image: read.image}
  write:
    type: image.Write
    params: {path: "${output}/inverted_{tick}.png"}
    inputs: {image: invert.image}
