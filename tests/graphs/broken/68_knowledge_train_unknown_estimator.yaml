# expect: 9:19: node 'train' (knowledge.Train): parameter 'estimators': 'tensor_magic' is no trainable estimator
graph: knowledge_train_unknown_estimator
nodes:
  train:
    type: knowledge.Train
    params:
      scene: ../../../sim/scenes/workplace.pov
      knowledge: /tmp/visatec-broken-graph-knowledge
      estimators: tensor_magic
