"""pytest suite of the rlfj Python module (ctest: python_rlfj)."""
import json
import math
import os
import subprocess
import tempfile

import numpy as np
import pytest

import rlfj


def imi2_mass_matrix(q):
    """M(q) of robots/imi2.yaml, written out from the description (t1..t3)."""
    t1, t2, t3 = 5.68, 0.43, 0.10
    c2 = math.cos(q[1])
    return np.array([[t1 + 2 * t3 * c2, t2 + t3 * c2], [t2 + t3 * c2, t2]])


def test_mass_matrix_of_imi2_is_the_description():
    M = rlfj.robot("imi2").mass_matrix([0.1, 0.2])
    assert M.shape == (2, 2)
    np.testing.assert_allclose(M, imi2_mass_matrix([0.1, 0.2]), rtol=0, atol=1e-15)


def test_robot_attributes():
    r = rlfj.robot("imi2")
    assert r.name == "imi2" and r.dof == 2
    assert r.param_names == ["t1", "t2", "t3", "t4", "t5"]
    np.testing.assert_array_equal(r.theta, [5.68, 0.43, 0.10, 0.7, 0.1])
    np.testing.assert_array_equal(r.K_m, [150, 18])
    assert r.controllers == ["psfb", "ofb"]
    assert "imi2" in rlfj.robots()


@pytest.mark.parametrize("name", ["imi2", "planar3", "puma560"])
def test_identities_between_model_functions(name):
    r = rlfj.robot(name)
    rng = np.random.default_rng(1)
    n = r.dof
    q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
    zero = np.zeros(n)
    M = r.mass_matrix(q)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12)
    # M q̈ is the q̈-linear part of the inverse dynamics.
    tau = r.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(tau - r.inverse_dynamics(q, qd, zero), M @ qdd, rtol=1e-10, atol=1e-10)
    # G is the inverse dynamics at rest.
    np.testing.assert_allclose(r.gravity(q), r.inverse_dynamics(q, zero, zero), rtol=1e-12, atol=1e-12)
    # Y θ_b = inverse dynamics (eq. 4).
    np.testing.assert_allclose(r.regressor(q, qd, qdd) @ r.base_parameters(), tau, rtol=1e-10, atol=1e-10)


def test_batches_equal_loops_bit_for_bit():
    r = rlfj.robot("planar3")
    rng = np.random.default_rng(2)
    N, n = 100, r.dof
    q, qd, qdd = (rng.uniform(-2, 2, (N, n)) for _ in range(3))
    cases = [
        (r.mass_matrix, (q,)),
        (r.coriolis_matrix, (q, qd)),
        (r.gravity, (q,)),
        (r.inverse_dynamics, (q, qd, qdd)),
        (r.regressor, (q, qd, qdd)),
    ]
    for f, args in cases:
        batch = f(*args)
        assert batch.shape[0] == N
        loop = np.stack([f(*(a[k] for a in args)) for k in range(N)])
        assert np.array_equal(batch, loop), f.__name__


def test_theta_changes_the_model():
    r = rlfj.robot("imi2")
    theta = r.theta.copy()
    theta[1] = 1.0  # t2
    assert r.mass_matrix([0.0, 0.0], theta)[1, 1] == 1.0


def test_bad_shapes_and_names_raise_value_error():
    r = rlfj.robot("imi2")
    with pytest.raises(ValueError, match=r"q: expected shape \(2,\) or \(N, 2\)"):
        r.mass_matrix([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="same N"):
        r.coriolis_matrix(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="unknown robot 'nosuch'"):
        rlfj.robot("nosuch")


def point():
    return {
        "q": [0.1, -0.2],
        "q_m": [0.12, -0.19],
        "qd_jet": [[0.0, 0.1], [0.2, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
        "gains": {"k": 3, "Psi": 1, "k_L": 10, "k_m": 10, "alpha1": 1, "alpha2": 1, "alpha3": 1, "k_f1": 1,
                  "k_f2": 1, "k_n2": 1e-3, "k_n3": 1e-3, "k_n4": 1e-3, "k_n5": 1e-3, "k_n6": 1e-3, "Gamma": 0.1,
                  "Gamma_L": 0.1, "Gamma_f": 0.1},
        "t": 0.5,
    }


def run_cli_eval(p):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(p, f)
    return subprocess.run([os.environ["RLFJ_EXE"], "eval", "imi2", f.name], capture_output=True, text=True), f.name


def test_eval_equals_the_cli_bit_for_bit():
    p = point()
    out = rlfj.eval(rlfj.robot("imi2"), p)
    cli, path = run_cli_eval(p)
    os.unlink(path)
    assert cli.returncode == 0, cli.stderr
    assert out == json.loads(cli.stdout)  # floats compared exactly
    assert out["status"] == "ok"
    assert len(out["intermediates"]["u"]) == 2


def test_eval_accepts_numpy():
    p = point()
    p["q"] = np.array(p["q"])
    p["qd_jet"] = np.array(p["qd_jet"])
    assert rlfj.eval(rlfj.robot("imi2"), p) == rlfj.eval(rlfj.robot("imi2"), point())


def test_bad_point_raises_input_error_with_the_cli_message():
    p = point()
    del p["q"]
    with pytest.raises(rlfj.InputError) as e:
        rlfj.eval(rlfj.robot("imi2"), p)
    assert isinstance(e.value, ValueError)
    cli, path = run_cli_eval(p)
    os.unlink(path)
    assert cli.returncode == 2
    # The same message, with the file named as given (a path for the CLI).
    # (its last line: the CLI first says which robot it loaded)
    assert cli.stderr.strip().splitlines()[-1] == "rlfj: error: " + str(e.value).replace("<point>", path)
