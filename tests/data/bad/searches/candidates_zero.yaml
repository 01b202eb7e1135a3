name: bad_search
base: ../../../../scenarios/paper_imi2.yaml
set: {duration: 0.5}
search:
  gains:
    - {key: controller.gains.alpha1, low: 0.5, high: 5}
    - {key: "controller.gains.k[0]", low: 0.3, high: 30}
  candidates: 0
  refine: {rounds: 1, parents: 2, children: 3}
  limits: {max_abs_u: 500}
