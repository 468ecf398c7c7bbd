# expect: 7:14: node 'train' (knowledge.Train): parameter 'scene':
graph: knowledge_train_missing_scene
nodes:
  train:
    type: knowledge.Train
    params:
      scene: no/such/workplace.pov
      knowledge: /tmp/visatec-broken-graph-knowledge
