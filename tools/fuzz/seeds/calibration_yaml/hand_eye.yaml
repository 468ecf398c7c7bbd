%YAML:1.0
---
tMc: [ 1.0e-02, 2.0e-02, 1.0e-01, 0., 0., 1.5707963267948966e+00 ]
method: tsai
pose_pairs: 10
