# classify.Train on a small table of Cartesian invariants, and
# classify.Predict applying the model trained from it (committed beside this
# graph, data/invariants_model.json) to the invariants at Harris corners.
graph: classify_train_and_predict
nodes:
  train:
    type: classify.Train
    params: {data: data/invariants.csv, model: trained/invariants_model.json, network: mlhp, hidden: 2}
  read: {type: image.Read, params: {path: ../../engine/data/images/*.png, grayscale: true}}
  corners: {type: features.Harris, inputs: {image: read.image}}
  invariants:
    type: features.CartesianInvariants
    params: {sigmas: [2.0]}
    inputs: {image: read.image, keypoints: corners.keypoints}
  predict:
    type: classify.Predict
    params: {model: data/invariants_model.json, select: object, threshold: 0.6}
    inputs: {keypoints: invariants.keypoints}
