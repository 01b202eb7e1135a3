#!/usr/bin/env python3
"""Writes the bad-input corpus of issue 10 (tests/data/bad/<kind>/*) and
EXPECTED.tsv: file, command, exit code, the key the message must name ('-':
a file-level error, the message must still name FILE:LINE). The files are
committed; rerun this after changing a case:  python3 tests/data/bad/make_corpus.py
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))

DESC = """name: badbot
description: single flexible-joint link
form: explicit
joints: [link]
parameters:
  I1: {value: 1.0, description: "link inertia"}
  mgl: 10.0
  fv: 0.05
mass_matrix:
  - ["I1"]
potential_energy: "mgl*(1 - cos(q1))"
friction: ["fv"]
actuators:
  J: [1.0]
  B: [0.1]
  K_m: [100.0]
  J_bar: 2
  K_m_bar: 150
"""

DESC2 = """name: badbot2
form: explicit
joints: [a, b]
parameters: {m1: 1.0, m2: 2.0}
mass_matrix:
  - ["m1", "0"]
  - ["0", "m2"]
friction: ["0", "0"]
actuators: {J: [1, 1], B: [0.1, 0.1], K_m: [100, 100], J_bar: 2, K_m_bar: 150}
"""

SCEN = """name: bad_scenario
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
trajectory:
  type: smooth_start_envelope
  amplitude: 1.0
duration: 1
"""

GAINS = """robot: imi2
controller:
  name: psfb
  gains:
    k: [3.05, 1.625]
    Psi: [1.3, 1.85]
    k_L: [40, 7]
    k_m: [67, 40]
    alpha1: 1.7
    alpha2: 0.6
    alpha3: 1.25
    k_f1: 1
    k_f2: 5
    k_n2: 0.0015
    k_n3: 1.0e-6
    k_n4: 5.0e-6
    k_n5: 7.5e-5
    k_n6: 1.0e-4
    Gamma: 0.1
    Gamma_L: 1
    Gamma_f: 0
"""

POINT = """{"t": 1.5,
 "q": [0.1, -0.2],
 "q_m": [0.12, -0.18],
 "qd_jet": [[0, 0], [0.5, 0.5], [0, 0], [-1, -1], [0, 0]],
 "gains": {"k": [3.05, 1.625], "Psi": [1.3, 1.85], "k_L": [40, 7], "k_m": [67, 40],
           "alpha1": 1.7, "alpha2": 0.6, "alpha3": 1.25, "k_f1": 1, "k_f2": 5,
           "k_n2": 0.0015, "k_n3": 1e-6, "k_n4": 5e-6, "k_n5": 7.5e-5, "k_n6": 1e-4,
           "Gamma": 0.1, "Gamma_L": 1, "Gamma_f": 0}}
"""

def log(rows=40, edit=None, header="t,q1,q2,q_m1,q_m2,u1,u2"):
    lines = [header]
    for k in range(rows):
        t = k * 0.001
        lines.append("%.3f,%g,%g,%g,%g,%g,%g" % (t, 0.1 * k, -0.1 * k, 0.11 * k, -0.09 * k, 1.0, -1.0))
    if edit:
        edit(lines)
    return "\n".join(lines) + "\n"

def set_line(i, text):
    def f(lines):
        lines[i] = text
    return f

CMD = {
    "descriptions": "codegen {file} -o {out}/gen",
    "scenarios": "simulate {file} -o {out}/run --no-plots",
    "gains": "verify gains {file}",
    "points": "eval imi2 {file}",
    "logs": "identify {file} --robot imi2 -o {out}/id",
    # A bad URDF is named in the error, read through its side YAML (same stem).
    "urdf": "codegen {yaml} -o {out}/gen",
    "urdf_side": "codegen {file} -o {out}/gen",
    "searches": "sweep {file} -o {out}/search --no-plots",
}

cases = []  # (kind, name, bytes, key)

def add(kind, name, text, key):
    cases.append((kind, name, text.encode() if isinstance(text, str) else text, key))

r = lambda a, b, base=DESC: base.replace(a, b, 1)
# --- descriptions
add("descriptions", "duplicate_top_key.yaml", DESC + "name: other\n", "name")
add("descriptions", "duplicate_nested_key.yaml", r("  J: [1.0]\n", "  J: [1.0]\n  J: [2.0]\n"), "actuators.J")
add("descriptions", "joint_name_quote.yaml", r("joints: [link]", 'joints: ["li\\"nk"]'), "joints[0]")
add("descriptions", "joint_name_newline.yaml", r("joints: [link]", 'joints: ["li\\nnk"]'), "joints[0]")
add("descriptions", "joint_name_keyword.yaml", r("joints: [link]", "joints: [int]"), "joints[0]")
add("descriptions", "joint_name_twice.yaml", DESC2.replace("joints: [a, b]", "joints: [a, a]"), "joints[1]")
add("descriptions", "parameter_keyword.yaml", r("  mgl: 10.0\n", "  mgl: 10.0\n  class: 1.0\n"), "parameters.class")
add("descriptions", "parameter_reserved.yaml", r("  mgl: 10.0\n", "  mgl: 10.0\n  __x: 1.0\n"), "parameters.__x")
add("descriptions", "name_keyword.yaml", r("name: badbot", "name: namespace"), "name")
add("descriptions", "B_overflows.yaml", r("B: [0.1]", "B: [1e400]"), "actuators.B[0]")
add("descriptions", "K_m_overflows.yaml", r("K_m: [100.0]", "K_m: [1e400]"), "actuators.K_m[0]")
add("descriptions", "J_bar_underflows.yaml", r("J_bar: 2", "J_bar: 1e-400"), "actuators.J_bar")
add("descriptions", "constant_too_large.yaml", r("value: 1.0", "value: 1e300"), "parameters.I1.value")
add("descriptions", "rational_bomb.yaml", r('["I1"]', '["I1 + 1e-99999999"]'), "mass_matrix[0][0]")
add("descriptions", "long_literal.yaml", r('["I1"]', '["1234567890123456789012345678901234567890123*I1"]'), "mass_matrix[0][0]")
add("descriptions", "power_tower.yaml", r('"mgl*(1 - cos(q1))"', '"mgl*10^(10^10)"'), "potential_energy")
add("descriptions", "power_chain.yaml", r('"mgl*(1 - cos(q1))"', '"mgl*2^3^4"'), "potential_energy")
add("descriptions", "huge_power.yaml", r('"mgl*(1 - cos(q1))"', '"mgl*7^100000"'), "potential_energy")
add("descriptions", "unknown_function.yaml", r('["fv"]', '["factorial(100000)"]'), "friction[0]")
add("descriptions", "zeta_function.yaml", r('"mgl*(1 - cos(q1))"', '"zeta(q1)"'), "potential_energy")
add("descriptions", "deep_parentheses.yaml", r('"mgl*(1 - cos(q1))"', '"' + "(" * 40 + "q1" + ")" * 40 + '"'), "potential_energy")
add("descriptions", "expression_backtick.yaml", r('"mgl*(1 - cos(q1))"', '"mgl*`q1`"'), "potential_energy")
add("descriptions", "invalid_utf8.yaml", DESC.encode().replace(b"single", b"sin\xffgle"), "-")
add("descriptions", "empty.yaml", "", "-")
add("descriptions", "comment_only.yaml", "# nothing here\n", "-")
add("descriptions", "non_scalar_key.yaml", DESC + "? [a, b]\n: 1\n", "-")
add("descriptions", "second_document.yaml", DESC + "---\nname: x\n", "-")
add("descriptions", "deep_nesting.yaml", r("description: single flexible-joint link", "description: " + "[" * 100 + "]" * 100), "-")
add("descriptions", "top_level_list.yaml", "- name: x\n- form: explicit\n", "-")
add("descriptions", "missing_actuators.yaml", DESC.split("actuators:")[0], "actuators")
# --- scenarios
s = lambda a, b: SCEN.replace(a, b, 1)
add("scenarios", "name_newline.yaml", s("name: bad_scenario", 'name: "x\\n!touch INJECTED"'), "name")
add("scenarios", "name_carriage_return.yaml", s("name: bad_scenario", 'name: "x\\rsystem \\"touch INJECTED\\""'), "name")
add("scenarios", "description_escape.yaml", s("name: bad_scenario", 'description: "a\\x1b[2Jb"'), "description")
add("scenarios", "duplicate_duration.yaml", SCEN + "duration: 2\n", "duration")
add("scenarios", "duplicate_gain.yaml", s("    K_d: [60, 4]\n", "    K_d: [60, 4]\n    K_p: [1, 1]\n"), "controller.gains.K_p")
add("scenarios", "sample_rate_huge.yaml", SCEN + "mode: sampled\nsample_rate: 1e12\n", "sample_rate")
add("scenarios", "log_rate_huge.yaml", SCEN + "outputs: {log_rate: 1e12}\n", "outputs.log_rate")
add("scenarios", "log_too_large.yaml", s("duration: 1", "duration: 100000") + "outputs: {log_rate: 10000}\n", "outputs.log_rate")
add("scenarios", "max_log_bytes_tiny.yaml", SCEN + "outputs: {max_log_bytes: 1}\n", "outputs.max_log_bytes")
add("scenarios", "too_many_samples.yaml", s("duration: 1", "duration: 1000000") + "mode: sampled\nsample_rate: 1000000\n", "sample_rate")
add("scenarios", "duration_1e300.yaml", s("duration: 1", "duration: 1e300"), "duration")
add("scenarios", "duration_1e400.yaml", s("duration: 1", "duration: 1e400"), "duration")
add("scenarios", "duration_zero.yaml", s("duration: 1", "duration: 0"), "duration")
add("scenarios", "duration_negative.yaml", s("duration: 1", "duration: -5"), "duration")
add("scenarios", "duration_inf.yaml", s("duration: 1", "duration: .inf"), "duration")
add("scenarios", "duration_nan.yaml", s("duration: 1", "duration: .nan"), "duration")
add("scenarios", "duration_hex.yaml", s("duration: 1", "duration: 0x10"), "duration")
add("scenarios", "duration_below_one_sample.yaml", s("duration: 1", "duration: 1e-7") + "mode: sampled\n", "duration")
add("scenarios", "duration_lost_in_t0.yaml", s("duration: 1", "duration: 1e-12\nt0: 100000"), "duration")
add("scenarios", "t0_huge.yaml", SCEN + "t0: 1e300\n", "t0")
add("scenarios", "rtol_zero.yaml", SCEN + "tolerances: {rtol: 0}\n", "tolerances.rtol")
add("scenarios", "atol_huge.yaml", SCEN + "tolerances: {atol: 1e10}\n", "tolerances.atol")
add("scenarios", "max_steps_huge.yaml", SCEN + "tolerances: {max_steps: 1e12}\n", "tolerances.max_steps")
add("scenarios", "stop_when_negative.yaml", SCEN + "stop_when: {max_abs_u: -1}\n", "stop_when.max_abs_u")
add("scenarios", "stop_when_unknown_key.yaml", SCEN + "stop_when: {max_u: 10}\n", "stop_when")
add("scenarios", "accuracy_tighten_below_one.yaml", SCEN + "accuracy: {tighten: 0.5}\n", "accuracy.tighten")
add("scenarios", "accuracy_tighten_huge.yaml", SCEN + "accuracy: {tighten: 1e9}\n", "accuracy.tighten")
add("scenarios", "accuracy_window_outside.yaml", SCEN + "accuracy: {window: [0, 5]}\n", "accuracy.window")
add("scenarios", "accuracy_check_choice.yaml", SCEN + "accuracy: {check: sometimes}\n", "accuracy.check")
add("scenarios", "gain_overflow.yaml", s("K_p: [400, 40]", "K_p: [1e400, 40]"), "controller.gains.K_p")
add("scenarios", "gain_too_large.yaml", s("K_p: [400, 40]", "K_p: [1e300, 40]"), "controller.gains.K_p")
add("scenarios", "amplitude_huge.yaml", s("amplitude: 1.0", "amplitude: 1e9"), "trajectory.amplitude")
add("scenarios", "omega_inf.yaml", s("amplitude: 1.0", "amplitude: 1.0\n  omega: .inf"), "trajectory.omega")
add("scenarios", "initial_state_nan.yaml", SCEN + "initial_state: {q: [.nan, 0]}\n", "initial_state.q")
add("scenarios", "torque_limit_overflow.yaml", SCEN + "mode: sampled\ntorque_limit: [1e400, 1]\n", "torque_limit")
add("scenarios", "noise_huge.yaml", SCEN + "mode: sampled\nmeasurement: {link_noise_std: 1e12}\n", "measurement.link_noise_std")
add("scenarios", "stability_limit_detection_not_bool.yaml", SCEN + "tolerances: {stability_limit_detection: 1}\n", "tolerances.stability_limit_detection")
add("scenarios", "inter_sample_method_unknown.yaml", SCEN + "mode: sampled\ninter_sample_method: rk45\n", "inter_sample_method")
add("scenarios", "seed_negative.yaml", SCEN + "mode: sampled\nmeasurement: {seed: -1}\n", "measurement.seed")
add("scenarios", "steady_window_huge.yaml", SCEN + "outputs: {steady_state_window: 1e300}\n", "outputs.steady_state_window")
add("scenarios", "plant_K_m_overflow.yaml", SCEN + "plant: {K_m: [1e400, 18]}\n", "plant.K_m")
add("scenarios", "plant_theta_huge.yaml", SCEN + "plant: {theta: {t4: 1e14}}\n", "plant.theta.t4")
add("scenarios", "q_d_singular_at_t0.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", '  type: expression\n  q_d: ["1/t", "0"]\n'), "trajectory.q_d[0]")
add("scenarios", "q_d_log_at_t0.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", '  type: expression\n  q_d: ["0", "log(t)"]\n'), "trajectory.q_d[1]")
add("scenarios", "q_d_power_tower.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", '  type: expression\n  q_d: ["10^(10^10)*t", "0"]\n'), "trajectory.q_d[0]")
add("scenarios", "q_d_rational_bomb.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", '  type: expression\n  q_d: ["1e-99999999*t", "0"]\n'), "trajectory.q_d[0]")
add("scenarios", "fourier_too_many_harmonics.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", "  type: fourier\n  omega_f: 1\n  joints:\n    - {a: [" + ",".join(["0"] * 1001) + "], b: [" + ",".join(["0"] * 1001) + "]}\n    - {a: [0], b: [0]}\n"), "trajectory.joints[0].a")
FOURIER = "  type: fourier\n  omega_f: 1\n  joints:\n    - {a: [0.1], b: [0]}\n    - {a: [0.1], b: [0]}\n"
# The start envelope's rate (fourier with c) must be positive and finite.
add("scenarios", "fourier_c_zero.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", FOURIER + "  c: 0\n"), "trajectory.c")
add("scenarios", "fourier_c_negative.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", FOURIER + "  c: -0.1\n"), "trajectory.c")
add("scenarios", "fourier_c_overflow.yaml", s("  type: smooth_start_envelope\n  amplitude: 1.0\n", FOURIER + "  c: 1e400\n"), "trajectory.c")
# initial_state: a mapping or the word held_equilibrium.
add("scenarios", "initial_state_word_misspelt.yaml", SCEN + "initial_state: held\n", "initial_state")
add("scenarios", "invalid_utf8.yaml", SCEN.encode().replace(b"bad_scenario", b"bad\xc3\x28scenario"), "-")
add("scenarios", "empty.yaml", "", "-")
add("scenarios", "non_scalar_key.yaml", SCEN + "{a: 1}: 2\n", "-")
add("scenarios", "null_key.yaml", SCEN + "~: 2\n", "-")
add("scenarios", "deep_nesting.yaml", SCEN + "x: " + "[" * 200 + "]" * 200 + "\n", "-")
add("scenarios", "alias_bomb.yaml", SCEN + "".join("b%d: &b%d [%s]\n" % (i, i, ", ".join(["*b%d" % (i - 1)] * 10) if i else "x") for i in range(9)), "-")
add("scenarios", "missing_robot.yaml", SCEN.replace("robot: imi2\n", ""), "robot")
add("scenarios", "malformed.yaml", s("duration: 1", "duration: [1"), "-")
PSFB_SCEN = GAINS + "trajectory: {type: smooth_start_envelope}\nduration: 1\n"
add("scenarios", "psfb_gain_inf.yaml", PSFB_SCEN.replace("alpha1: 1.7", "alpha1: .inf"), "controller.gains.alpha1")
add("scenarios", "psfb_gain_hex.yaml", PSFB_SCEN.replace("k_f2: 5", "k_f2: 0x10"), "controller.gains.k_f2")
add("scenarios", "psfb_gain_overflow.yaml", PSFB_SCEN.replace("Psi: [1.3, 1.85]", "Psi: [1.3, 1e999]"), "controller.gains.Psi")
# --- gains (verify gains reads robot and controller.gains)
g = lambda a, b: GAINS.replace(a, b, 1)
add("gains", "duplicate_gain.yaml", g("    alpha1: 1.7\n", "    alpha1: 1.7\n    alpha1: 2\n"), "controller.gains.alpha1")
add("gains", "gain_overflow.yaml", g("alpha1: 1.7", "alpha1: 1e400"), "controller.gains.alpha1")
add("gains", "gain_not_a_number.yaml", g("alpha1: 1.7", "alpha1: fast"), "controller.gains.alpha1")
# `nominal` is a value for the initial estimates only (runtime/controller_registry.h).
add("gains", "gain_nominal_not_an_estimate.yaml", g("alpha1: 1.7", "alpha1: nominal"), "controller.gains.alpha1")
add("gains", "estimate_nominal_misspelt.yaml", g("alpha1: 1.7", "alpha1: 1.7\n    Phi_v_hat0: nominall"),
    "controller.gains.Phi_v_hat0")
add("gains", "empty.yaml", "", "-")
add("gains", "invalid_utf8.yaml", GAINS.encode() + b"# \xfe\n", "-")
add("gains", "missing_gains.yaml", "robot: imi2\ncontroller: {name: psfb}\n", "controller.gains")
# --- eval points
p = lambda a, b: POINT.replace(a, b, 1)
add("points", "gain_1e308.json", p('"k": [3.05, 1.625]', '"k": [1e308, 1.625]'), "gains.k")
add("points", "gain_1e999.json", p('"k": [3.05, 1.625]', '"k": [1e999, 1.625]'), "gains.k")
add("points", "q_1e-400.json", p('"q": [0.1, -0.2]', '"q": [1e-400, -0.2]'), "q")
add("points", "duplicate_key.json", p('"q": [0.1, -0.2],', '"q": [0.1, -0.2],\n "q": [0, 0],'), "q")
add("points", "duplicate_gain.json", p('"alpha1": 1.7,', '"alpha1": 1.7, "alpha1": 2,'), "gains.alpha1")
add("points", "trailing_comma.json", p('"q_m": [0.12, -0.18],', '"q_m": [0.12, -0.18,],'), "-")
add("points", "nan_literal.json", p('"q": [0.1, -0.2]', '"q": [NaN, -0.2]'), "-")
add("points", "invalid_utf8.json", POINT.encode().replace(b'"t"', b'"t\xff"'), "-")
add("points", "deep_nesting.json", p('"t": 1.5', '"t": ' + "[" * 100 + "]" * 100), "-")
add("points", "empty.json", "", "-")
add("points", "missing_q.json", p(' "q": [0.1, -0.2],\n', ""), "q")
add("points", "wrong_size.json", p('"q": [0.1, -0.2]', '"q": [0.1, -0.2, 0.3]'), "q")
add("points", "unknown_key.json", p('"t": 1.5,', '"t": 1.5, "speed": 3,'), "speed")
add("points", "string_number.json", p('"q": [0.1, -0.2]', '"q": ["0.1", -0.2]'), "q")
add("points", "t_not_a_number.json", p('"t": 1.5', '"t": "soon"'), "t")
add("points", "top_level_list.json", "[1, 2, 3]\n", "-")
# --- logs
add("logs", "inf_torque.csv", log(edit=set_line(12, "0.011,1.1,-1.1,1.21,-0.99,inf,-1")), "u1")
add("logs", "overflow_q.csv", log(edit=set_line(5, "0.004,1e400,-0.4,0.44,-0.36,1,-1")), "q1")
add("logs", "nan_motor.csv", log(edit=set_line(7, "0.006,0.6,-0.6,nan,-0.54,1,-1")), "q_m1")
add("logs", "text_time.csv", log(edit=set_line(3, "soon,0.2,-0.2,0.22,-0.18,1,-1")), "t")
add("logs", "truncated_line.csv", log(edit=set_line(9, "0.008,0.8,-0.8")), "-")
add("logs", "time_decreasing.csv", log(edit=set_line(10, "0.001,0.9,-0.9,0.99,-0.81,1,-1")), "t")
add("logs", "empty.csv", "", "-")
add("logs", "header_invalid_utf8.csv", log(header="t,q1,q2,q_m1,q_m2,u1,u2\xff").encode("latin-1"), "-")
add("logs", "missing_column.csv", log(header="t,q1,q2,q_m1,q_m2,u1,v2"), "u2")
add("logs", "non_uniform.csv", log(edit=set_line(15, "0.0145,1.4,-1.4,1.54,-1.26,1,-1")), "t")
add("logs", "too_few_rows.csv", log(rows=5), "-")

# --- URDF (form: urdf): NAME.urdf read through NAME.yaml
URDF = """<?xml version="1.0"?>
<robot name="bad2">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.2 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
"""

def side(name, base="base", tip="l2", extra=""):
    return ("name: badurdf\nform: urdf\nurdf: %s\nbase_link: %s\ntip_link: %s\n%s"
            "actuators: {J: [1, 1], B: [0.1, 0.1], K_m: [100, 100], J_bar: 2, K_m_bar: 150}\n"
            "controllers: []\n") % (name, base, tip, extra)

def add_urdf(name, urdf_text, key):
    add("urdf", name + ".urdf", urdf_text, key)
    cases.append(("urdf_yaml", name + ".yaml", side(name + ".urdf").encode(), None))

u = lambda a, b: URDF.replace(a, b, 1)
add_urdf("not_xml", URDF[:200], "-")
add_urdf("undeclared_link", u('<link name="l2">', '<link name="l3">'), "-")
add_urdf("missing_inertial", u("""  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>""", '  <link name="l2"/>'), "link[l2].inertial")
add_urdf("zero_mass", u('<mass value="1.0"/>', '<mass value="0"/>'), "link[l1].inertial.mass")
add_urdf("negative_inertia", u('ixx="0.005"', 'ixx="-0.005"'), "link[l2].inertial.inertia")
add_urdf("inertia_triangle", u('iyy="0.02" iyz="0" izz="0.02"', 'iyy="0.02" iyz="0" izz="0.04"'), "link[l1].inertial.inertia")
add_urdf("prismatic_on_chain", u('<joint name="j2" type="revolute">', '<joint name="j2" type="prismatic">'), "joint[j2].type")
add_urdf("floating_on_chain", u('<joint name="j2" type="revolute">', '<joint name="j2" type="floating">'), "joint[j2].type")
add_urdf("huge_joint_origin", u('<origin xyz="0 0 0.1" rpy="0 0 0"/>', '<origin xyz="1e300 0 0.1" rpy="0 0 0"/>'), "joint[j1].origin.xyz")
add_urdf("tiny_inertia", u('ixx="0.005"', 'ixx="1e-40"'), "link[l2].inertial.inertia")
add_urdf("huge_inertial_origin", u('<origin xyz="0.1 0 0"/>', '<origin xyz="1e20 0 0"/>'), "link[l1].inertial.origin.xyz")
add_urdf("zero_axis", u('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), "joint[j1].axis")
add_urdf("joint_name_keyword", URDF.replace('"j2"', '"int"'), "joint[int]")
add_urdf("mimic_on_chain", u('<axis xyz="0 0 1"/>\n    <limit lower="-3" upper="3" effort="10" velocity="1"/>\n  </joint>\n  <link name="l2">',
                             '<axis xyz="0 0 1"/>\n    <limit lower="-3" upper="3" effort="10" velocity="1"/>\n    <mimic joint="j1"/>\n  </joint>\n  <link name="l2">'), "joint[j2].mimic")
cases.append(("urdf_yaml", "good.urdf", URDF.encode(), None))  # what the side-file cases read
add("urdf_side", "unknown_tip_link.yaml", side("good.urdf", tip="hand"), "tip_link")
add("urdf_side", "unknown_base_link.yaml", side("good.urdf", base="world"), "base_link")
add("urdf_side", "tip_not_below_base.yaml", side("good.urdf", base="l2", tip="l1"), "tip_link")
add("urdf_side", "no_moving_joint.yaml", side("good.urdf", base="l1", tip="l1"), "tip_link")
add("urdf_side", "missing_urdf_file.yaml", side("nowhere.urdf"), "urdf")
add("urdf_side", "friction_wrong_length.yaml", side("good.urdf", extra="friction: [0.1]\n"), "friction")

# --- gain searches and listed points (rlfj sweep, sweep/gain_search_spec.h, docs/gain_search.md)
SEARCH = """name: bad_search
base: ../../../../scenarios/paper_imi2.yaml
set: {duration: 0.5}
search:
  gains:
    - {key: controller.gains.alpha1, low: 0.5, high: 5}
    - {key: "controller.gains.k[0]", low: 0.3, high: 30}
  candidates: 8
  refine: {rounds: 1, parents: 2, children: 3}
  limits: {max_abs_u: 500}
"""
q = lambda a, b: SEARCH.replace(a, b, 1)
add("searches", "gain_low_above_high.yaml", q("low: 0.5, high: 5", "low: 5, high: 0.5"), "search.gains[0].high")
add("searches", "gain_log_low_zero.yaml", q("low: 0.3, high: 30", "low: 0, high: 30"), "search.gains[1].low")
add("searches", "gain_unknown_key.yaml", q("controller.gains.alpha1", "controller.gains.alpha9"), "search.gains")
add("searches", "gain_bad_path.yaml", q("controller.gains.alpha1", "controller..alpha1"), "search.gains[0].key")
add("searches", "gain_twice.yaml", q('"controller.gains.k[0]"', "controller.gains.alpha1"), "search.gains[1].key")
add("searches", "gain_also_set.yaml", q("set: {duration: 0.5}", "set: {duration: 0.5, controller.gains.alpha1: 2}"), "search.gains[0].key")
add("searches", "candidates_zero.yaml", q("candidates: 8", "candidates: 0"), "search.candidates")
add("searches", "candidates_missing.yaml", q("  candidates: 8\n", ""), "search.candidates")
add("searches", "refine_no_parents.yaml", q("parents: 2", "parents: 0"), "search.refine.parents")
add("searches", "objective_unknown.yaml", q("  limits:", "  objective: speed\n  limits:"), "search.objective")
add("searches", "limit_negative.yaml", q("max_abs_u: 500", "max_abs_u: -500"), "search.limits.max_abs_u")
add("searches", "confirm_sets_a_gain.yaml", SEARCH + "  confirm: {best: 2, set: {controller.gains.alpha1: 2}}\n", "search.confirm.set.controller.gains.alpha1")
add("searches", "unknown_search_key.yaml", SEARCH + "  population: 40\n", "search.population")
add("searches", "search_with_grid.yaml", SEARCH + "grid:\n  - {key: sample_rate, values: [2500]}\n", "grid")
SWEEP_POINTS = """name: bad_points
base: ../../../../scenarios/paper_imi2.yaml
points:
  keys: [controller.gains.alpha1, "controller.gains.k[0]"]
  values:
    - [1.7, 3.05]
    - [1.2, 2.0]
"""
add("searches", "points_row_too_short.yaml", SWEEP_POINTS.replace("[1.2, 2.0]", "[1.2]"), "points.values[1]")
add("searches", "points_value_refused.yaml", SWEEP_POINTS.replace("[1.2, 2.0]", "[-1.2, 2.0]"), "points.values")
add("searches", "points_scale_wrong.yaml", SWEEP_POINTS.replace("  values:", "  scale: [log]\n  values:"), "points.scale")

rows = ["# file\tcommand\texit\tkey  (generated by make_corpus.py; {file} and {out} are filled in by the test)"]
for kind, name, data, key in cases:
    folder = {"urdf_yaml": "urdf", "urdf_side": "urdf"}.get(kind, kind)
    d = os.path.join(HERE, folder)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)
    if key is not None:  # a side file that only carries its URDF's case
        rows.append("\t".join([folder + "/" + name, CMD[kind], "2", key]))
with open(os.path.join(HERE, "EXPECTED.tsv"), "w") as f:
    f.write("\n".join(rows) + "\n")
print(len(rows) - 1, "cases")
