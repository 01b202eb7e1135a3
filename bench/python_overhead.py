"""Python call overhead of rlfj.Robot.mass_matrix (issue 12, Deliver 4):
ns per call for one state, and ns per state for a batch of 10^4 states, on
imi2 and puma560. Compare with model_bench's C++ M(q) (scripts/bench).
Run: PYTHONPATH=build/python python3 bench/python_overhead.py
"""
import timeit

import numpy as np

import rlfj

for name in ["imi2", "puma560"]:
    r = rlfj.robot(name)
    rng = np.random.default_rng(0)
    q1 = rng.uniform(-1, 1, r.dof)
    qN = rng.uniform(-1, 1, (10000, r.dof))
    reps = 20000
    single = min(timeit.repeat(lambda: r.mass_matrix(q1), number=reps, repeat=5)) / reps
    batch = min(timeit.repeat(lambda: r.mass_matrix(qN), number=10, repeat=5)) / 10 / len(qN)
    print(f"{name}: mass_matrix single {single * 1e9:.0f} ns per call, batch of 10^4 {batch * 1e9:.1f} ns per state")
