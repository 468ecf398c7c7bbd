# A node written in Python between two C++ nodes: image.Read -> py.CannyEdges
# (cv2.Canny, pipelines/python_nodes.py) -> image.Write. The `python:` list
# names the files whose visatec.Node classes become node types.
#   visatec run pipelines/python_filter.yaml [--set output=/tmp/canny] [--set high=200]
graph: python_filter
description: Canny edges of the sample images by a Python node (cv2) between C++ nodes
params:
  input: images/*.*
  output: ../build/output/python_filter
  high: 150.0
python: [python_nodes.py]
nodes:
  read:
    type: image.Read
    params: {path: "${input}", grayscale: true}
  edges:
    type: py.CannyEdges
    params: {low: 50.0, high: "${high}"}
    inputs: {image: read.image}
  write:
    type: image.Write
    params: {path: "${output}/edges_{tick:03}.png"}
    inputs: {image: edges.image}
