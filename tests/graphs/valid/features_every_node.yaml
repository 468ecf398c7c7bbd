# Every node type of the features area over one image.
graph: features_every_node
nodes:
  read: {type: image.Read, params: {path: ../../engine/data/images/*.png, grayscale: true}}
  harris: {type: features.Harris, inputs: {image: read.image}}
  invariants:
    type: features.CartesianInvariants
    params: {sigmas: [1.5, 3.0]}
    inputs: {image: read.image, keypoints: harris.keypoints}
  patches: {type: features.LogPolarPatch, inputs: {image: read.image, keypoints: harris.keypoints}}
  orientation: {type: features.OrientationTensor, inputs: {image: read.image}}
  scene_tensor: {type: features.SceneTensor2D, inputs: {image: read.image}}
  doublets: {type: features.TensorDoublets, inputs: {features: scene_tensor.features}}
  multivector: {type: features.StructureMultivector, inputs: {image: read.image}}
  overlay:
    type: features.KeypointsOverlay
    inputs: {image: read.image, keypoints: scene_tensor.keypoints, doublets: doublets.doublets}
  json: {type: features.KeypointsWriteJson, params: {path: "keypoints/{tick}.json"}, inputs: {keypoints: invariants.keypoints}}
