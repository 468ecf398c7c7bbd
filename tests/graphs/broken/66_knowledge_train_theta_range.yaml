# expect: 10:21: node 'train' (knowledge.Train): parameter 'theta_to_deg': must be at least theta_from
graph: knowledge_train_theta_range
nodes:
  train:
    type: knowledge.Train
    params:
      scene: ../../../sim/scenes/workplace.pov
      knowledge: /tmp/visatec-broken-graph-knowledge
      theta_from_deg: 30
      theta_to_deg: 10
