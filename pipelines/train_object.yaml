# Trains a sim object on the half-sphere (seed 6.1.2; defaults of 4.2.3: theta
# 0-40 deg, phi 0-180 deg, 10 deg steps, black velvet) into a knowledge base in
# the BOP layout, with a contact sheet of the views. A second run with other
# grid settings extends the base with the views it lacks.
#   visatec run pipelines/train_object.yaml [--set object=motor_housing] [--set theta_step=5]
graph: train_object
description: Render a sim object from a half-sphere of views and train every trainable estimator
params:
  object: power_socket
  knowledge: ../build/knowledge
  background: black_velvet
  theta_from: 0
  theta_to: 40
  theta_step: 10
  phi_from: 0
  phi_to: 180
  phi_step: 10
  distance: 0.4
  roll: 0                 # the camera's roll about its optical axis, degrees (90: the object's vertical along the image's width)
  width: 320
  height: 240
  antialias: 0
  estimators: ""          # comma-separated; empty: every trainable estimator
  optimal_view: false     # then choose the optimal view (seed 6.1.2) and record it
nodes:
  train:
    type: knowledge.Train
    params:
      object: "${object}"
      scene: ../sim/scenes/workplace.pov
      knowledge: "${knowledge}/${object}"
      background: "${background}"
      theta_from_deg: "${theta_from}"
      theta_to_deg: "${theta_to}"
      theta_step_deg: "${theta_step}"
      phi_from_deg: "${phi_from}"
      phi_to_deg: "${phi_to}"
      phi_step_deg: "${phi_step}"
      distance: "${distance}"
      roll_deg: "${roll}"
      width: "${width}"
      height: "${height}"
      antialias: "${antialias}"
      estimators: "${estimators}"
      optimal_view: "${optimal_view}"
