# expect: 9:19: node 'train' (knowledge.Train): parameter 'phi_to_deg': phi must span less than 360 deg
graph: knowledge_train_phi_span
nodes:
  train:
    type: knowledge.Train
    params:
      scene: ../../../sim/scenes/workplace.pov
      knowledge: /tmp/visatec-broken-graph-knowledge
      phi_to_deg: 360
