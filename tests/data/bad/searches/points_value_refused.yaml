name: bad_points
base: ../../../../scenarios/paper_imi2.yaml
points:
  keys: [controller.gains.alpha1, "controller.gains.k[0]"]
  values:
    - [1.7, 3.05]
    - [-1.2, 2.0]
