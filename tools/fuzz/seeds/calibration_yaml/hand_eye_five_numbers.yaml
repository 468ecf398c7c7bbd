%YAML:1.0
---
tMc: [ 1.0e-02, 2.0e-02, 1.0e-01, 0., 0. ]
method: park
pose_pairs: 3
