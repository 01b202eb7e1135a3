#!/usr/bin/env python3
"""A hostile-input campaign against the real `rlfj` binary (issue 10), with
inputs generated here and not in the test corpus: every numeric key of a
scenario, a description and an eval point set to values a double cannot
hold or the key does not allow, injection attempts through every string that
reaches a plot, and broken logs. Counts, per kind: inputs, clear errors (exit
2 naming FILE:LINE: 'KEY'), other refusals, accepted, crashes (signal),
hangs (no exit within TIMEOUT s), injections (a marker file appeared) and
outputs lost (a refused `simulate --force` or `codegen --force` damaged the
earlier output).

    python3 scripts/hostile_inputs.py build/cli/rlfj [--corpus-only]

It also runs the corpus (tests/data/bad/EXPECTED.tsv) the same way, so that
an older binary can be measured on both. Every run is capped (file size 200
MB, address space 4 GB, TIMEOUT s): an old binary's log bomb or hang stays
contained.
"""
import os, re, shutil, signal, subprocess, sys, tempfile, hashlib, json, resource

RLFJ = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("--") else "build/cli/rlfj")
CORPUS_ONLY = "--corpus-only" in sys.argv
TIMEOUT = 30
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def limits():
    resource.setrlimit(resource.RLIMIT_FSIZE, (200 << 20, 200 << 20))
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
tmp = tempfile.mkdtemp(prefix="rlfj_hostile_")
MARK = os.path.join(tmp, "INJECTED")

SCEN = """name: hostile
robot: imi2
controller:
  name: rigid_pd
  gains:
    K_p: [400, 40]
    K_d: [60, 4]
    tau: 0.002
trajectory:
  type: smooth_start_envelope
  amplitude: 1.0
  omega: 2.5
  c: 0.01
duration: 0.2
mode: sampled
sample_rate: 2500
measurement:
  link_counts_per_rev: 20000
  link_noise_std: 0
  seed: 1
torque_limit: [50, 10]
initial_state:
  q: [0, 0]
tolerances:
  rtol: 1e-8
  atol: 1e-8
  max_steps: 100000
outputs:
  log_rate: 100
  steady_state_window: 0.1
  plots: false
"""
SCEN_KEYS = [  # (key path as the message names it, the text to replace)
    ("controller.gains.K_p", "K_p: [400, 40]", "K_p: [{v}, 40]"),
    ("controller.gains.K_d", "K_d: [60, 4]", "K_d: [60, {v}]"),
    ("controller.gains.tau", "tau: 0.002", "tau: {v}"),
    ("trajectory.amplitude", "amplitude: 1.0", "amplitude: {v}"),
    ("trajectory.omega", "omega: 2.5", "omega: {v}"),
    ("trajectory.c", "c: 0.01", "c: {v}"),
    ("duration", "duration: 0.2", "duration: {v}"),
    ("sample_rate", "sample_rate: 2500", "sample_rate: {v}"),
    ("measurement.link_counts_per_rev", "link_counts_per_rev: 20000", "link_counts_per_rev: {v}"),
    ("measurement.link_noise_std", "link_noise_std: 0", "link_noise_std: {v}"),
    ("measurement.seed", "seed: 1", "seed: {v}"),
    ("torque_limit", "torque_limit: [50, 10]", "torque_limit: [50, {v}]"),
    ("initial_state.q", "q: [0, 0]", "q: [{v}, 0]"),
    ("tolerances.rtol", "rtol: 1e-8", "rtol: {v}"),
    ("tolerances.atol", "atol: 1e-8", "atol: {v}"),
    ("tolerances.max_steps", "max_steps: 100000", "max_steps: {v}"),
    ("outputs.log_rate", "log_rate: 100", "log_rate: {v}"),
    ("outputs.steady_state_window", "steady_state_window: 0.1", "steady_state_window: {v}"),
]
BAD_VALUES = ["1e400", "-1e400", "1e-400", ".inf", "-.inf", ".nan", "1e300", "-1e300", "0x1p3", "1e99999",
              "1e16", "-1e16", "12abc", "[1, 2]", "{a: 1}", "''"]

DESC = open(os.path.join(os.path.dirname(RLFJ), "..", "..", "robots", "spong1.yaml")).read() if os.path.exists(
    os.path.join(os.path.dirname(RLFJ), "..", "..", "robots", "spong1.yaml")) else open("robots/spong1.yaml").read()
DESC = DESC.replace("name: spong1", "name: hostile1")
DESC_KEYS = [
    ("parameters.I1.value", "value: 1.0", "value: {v}"),
    ("actuators.J", "J: [1.0]", "J: [{v}]"),
    ("actuators.B", "B: [0.1]", "B: [{v}]"),
    ("actuators.K_m", "K_m: [100.0]", "K_m: [{v}]"),
    ("actuators.J_bar", "J_bar: 2", "J_bar: {v}"),
    ("actuators.K_m_bar", "K_m_bar: 150", "K_m_bar: {v}"),
]
EXPRS = ["1e-99999999*I1", "I1*1e400", "I1*10^(10^10)", "I1*2^3^4", "I1*9^99999", "factorial(99999)*I1",
         "I1*binomial(99999,5000)", "I1*zeta(3)", "I1*1e300*1e300*1e300", "I1*1e-200*1e-200", "I1*(" * 40 + "1" + ")" * 40,
         "I1 + `touch " + MARK + "`", "I1 + system(\"touch " + MARK + "\")", "I1\\n!touch x", "I1*q1^99",
         "I1*(2^(1/2))^10000", "I1 + 1/0", "I1 + log(0)", "I1 * Digits", "I1*" + "9" * 60]

POINT = """{"t": 1.5,
 "q": [0.1, -0.2],
 "q_m": [0.12, -0.18],
 "qd_jet": [[0, 0], [0.5, 0.5], [0, 0], [-1, -1], [0, 0]],
 "gains": {"k": [3.05, 1.625], "Psi": [1.3, 1.85], "k_L": [40, 7], "k_m": [67, 40],
           "alpha1": 1.7, "alpha2": 0.6, "alpha3": 1.25, "k_f1": 1, "k_f2": 5,
           "k_n2": 0.0015, "k_n3": 1e-6, "k_n4": 5e-6, "k_n5": 7.5e-5, "k_n6": 1e-4,
           "Gamma": 0.1, "Gamma_L": 1, "Gamma_f": 0}}
"""
POINT_KEYS = [("q", '"q": [0.1, -0.2]', '"q": [{v}, -0.2]'), ("q_m", '"q_m": [0.12, -0.18]', '"q_m": [0.12, {v}]'),
              ("qd_jet[1]", "[0.5, 0.5]", "[{v}, 0.5]"), ("gains.k", '"k": [3.05, 1.625]', '"k": [{v}, 1.625]'),
              ("gains.alpha1", '"alpha1": 1.7', '"alpha1": {v}'), ("gains.k_n3", '"k_n3": 1e-6', '"k_n3": {v}'),
              ("t", '"t": 1.5', '"t": {v}')]
POINT_VALUES = ["1e999", "-1e999", "1e-999", "1e308", "-1e308", "1e200", "NaN", "Infinity", "\"1\"", "null", "[]",
                "{}", "0x10", "1e16"]

stats = {}


def record(kind, outcome):
    stats.setdefault(kind, {}).setdefault(outcome, 0)
    stats[kind][outcome] += 1


def run(kind, args, file, key, expect_refusal=True):
    if os.path.exists(MARK):
        os.remove(MARK)
    try:
        p = subprocess.run([RLFJ] + args, capture_output=True, timeout=TIMEOUT, cwd=ROOT, preexec_fn=limits)
    except subprocess.TimeoutExpired:
        record(kind, "inputs")
        record(kind, "hang")
        print("HANG", kind, args)
        return None
    err = p.stderr.decode("utf-8", "replace")
    if os.path.exists(MARK):
        record(kind, "injection")
        print("INJECTION", kind, args)
    record(kind, "inputs")
    if p.returncode < 0:
        record(kind, "crash")
        print("CRASH", kind, args, err[:300])
        return p
    located = re.search(re.escape(file) + r":([1-9][0-9]*): ", err) is not None
    keyed = key is None or re.search(r"'" + re.escape(key) + r"([.\[][^']*)?':", err) is not None
    if p.returncode == 2 and located and keyed:
        record(kind, "clear error")
    elif p.returncode == 0:
        record(kind, "accepted")
        print("ACCEPTED", kind, args[:2])
    else:
        record(kind, "other refusal")
        print("UNCLEAR", kind, p.returncode, args[:3], err.strip()[:300])
    return p


def write(name, text):
    path = os.path.join(tmp, name)
    with open(path, "wb") as f:
        f.write(text if isinstance(text, bytes) else text.encode())
    return path


def tree_hash(d):
    h = hashlib.sha256()
    for root, _, files in sorted(os.walk(d)):
        for f in sorted(files):
            h.update(f.encode())
            h.update(open(os.path.join(root, f), "rb").read())
    return h.hexdigest()


ROOT = os.path.abspath(os.path.join(os.path.dirname(RLFJ), "..", ".."))
if not os.path.exists(os.path.join(ROOT, "scenarios")):
    ROOT = os.getcwd()

# The corpus, with this binary.
for row in open(os.path.join(REPO, "tests", "data", "bad", "EXPECTED.tsv")):
    if row.startswith("#") or not row.strip():
        continue
    file, command, code, key = row.rstrip("\n").split("\t")
    path = os.path.join(REPO, "tests", "data", "bad", file)
    out = tempfile.mkdtemp(dir=tmp)
    args = command.replace("{file}", path).replace("{out}", out).split()
    run("corpus " + file.split("/")[0], args, path, None if key == "-" else key)
    shutil.rmtree(out, ignore_errors=True)

def campaign():
    n = 0
    # A good run to protect: every refused `simulate --force` must leave it whole.
    good = write("good.yaml", SCEN)
    keep = os.path.join(tmp, "keep")
    subprocess.run([RLFJ, "simulate", good, "-o", keep, "--no-plots"], capture_output=True, cwd=ROOT)
    keep_hash = tree_hash(keep)

    for key, old, new in SCEN_KEYS:
        for v in BAD_VALUES:
            n += 1
            f = write("s%d.yaml" % n, SCEN.replace(old, new.format(v=v), 1))
            p = run("scenario numbers", ["simulate", f, "-o", keep, "--force", "--no-plots"], f, key)
            if p is not None and p.returncode != 0 and tree_hash(keep) != keep_hash:
                record("scenario numbers", "output lost")
                print("LOST", f)
                subprocess.run([RLFJ, "simulate", good, "-o", keep, "--force", "--no-plots"], capture_output=True, cwd=ROOT)
                keep_hash = tree_hash(keep)
            elif p is not None and p.returncode == 0:  # accepted: the folder is the new run now
                subprocess.run([RLFJ, "simulate", good, "-o", keep, "--force", "--no-plots"], capture_output=True, cwd=ROOT)
                keep_hash = tree_hash(keep)

    # Strings that reach plots (plots on), summary.md and meta.json.
    names = ["x\n!touch %s" % MARK, "x\r!touch %s" % MARK, "x\x0b!touch %s" % MARK, "x\x0c!touch %s" % MARK,
             "`touch %s`" % MARK, "x'\nsystem \"touch %s\"\n'" % MARK, "x'.system('touch %s').'" % MARK,
             "@x @y", "x\\'\n!touch %s" % MARK, "\u2028!touch %s" % MARK, "x\x1b]0;title\x07", "x" * 5000]
    for i, name in enumerate(names):
        import json
        text = SCEN.replace("name: hostile", "name: " + json.dumps(name), 1).replace("plots: false", "plots: true")
        f = write("n%d.yaml" % i, text)
        out = os.path.join(tmp, "nrun%d" % i)
        p = run("plot strings", ["simulate", f, "-o", out], f, "name")
        # Accepted names must not have run anything either (checked in run()).
    for i, name in enumerate(names[:6]):
        text = SCEN.replace("name: hostile", "name: ok\ndescription: " + json.dumps(name), 1)
        f = write("dd%d.yaml" % i, text)
        run("plot strings", ["simulate", f, "-o", os.path.join(tmp, "ddrun%d" % i), "--no-plots"], f, "description")

    # Descriptions: constants and expressions; a good generated folder to protect.
    gen = os.path.join(tmp, "gen")
    subprocess.run([RLFJ, "codegen", write("d_good.yaml", DESC), "-o", gen], capture_output=True, cwd=ROOT)
    gen_hash = tree_hash(gen)
    for key, old, new in DESC_KEYS:
        for v in BAD_VALUES:
            n += 1
            f = write("d%d.yaml" % n, DESC.replace(old, new.format(v=v), 1))
            p = run("description numbers", ["codegen", f, "-o", gen, "--force"], f, key)
            if p is not None and p.returncode != 0 and tree_hash(gen) != gen_hash:
                record("description numbers", "output lost")
                print("LOST", f)
            if p is not None and p.returncode == 0:
                subprocess.run([RLFJ, "codegen", os.path.join(tmp, "d_good.yaml"), "-o", gen, "--force"], capture_output=True, cwd=ROOT)
                gen_hash = tree_hash(gen)
    for i, e in enumerate(EXPRS):
        f = write("e%d.yaml" % i, DESC.replace('- ["I1"]', "- [" + json.dumps(e) + "]", 1))
        run("description expressions", ["codegen", f, "-o", os.path.join(tmp, "egen%d" % i)], f, "mass_matrix[0][0]")
    for i, j in enumerate(["li\"nk", "li\nnk", "int", "a b", "__x", "x" * 100, "ü", "link;system", "0a", "operator"]):
        f = write("j%d.yaml" % i, DESC.replace("joints: [link]", "joints: [" + json.dumps(j) + "]", 1))
        run("description names", ["codegen", f, "-o", os.path.join(tmp, "jgen%d" % i)], f, "joints[0]")

    # Eval points.
    for key, old, new in POINT_KEYS:
        for v in POINT_VALUES:
            n += 1
            f = write("p%d.json" % n, POINT.replace(old, new.format(v=v), 1))
            run("eval points", ["eval", "imi2", f], f, key)

    # Logs.
    def log_text(edit):
        lines = ["t,q1,q2,q_m1,q_m2,u1,u2"] + ["%.3f,%g,%g,%g,%g,1,-1" % (k * 0.001, 0.1 * k, -0.1 * k, 0.11 * k, -0.09 * k) for k in range(60)]
        edit(lines)
        return "\n".join(lines) + "\n"
    col_keys = ["t", "q1", "q2", "q_m1", "q_m2", "u1", "u2"]
    for c in range(7):
        for v in ["inf", "-inf", "nan", "1e400", "1e-400", "abc", "", "0x10", "1,2", "\xff"]:
            n += 1
            def edit(lines, c=c, v=v):
                f = lines[20].split(",")
                f[c] = v
                lines[20] = ",".join(f)
            f = write("l%d.csv" % n, log_text(edit).encode("latin-1"))
            key = col_keys[c] if v not in ("1,2",) else None
            run("logs", ["identify", f, "--robot", "imi2", "-o", os.path.join(tmp, "id%d" % n)], f, key)



if not CORPUS_ONLY:
    campaign()

print()
cols = ["inputs", "clear error", "other refusal", "accepted", "crash", "hang", "injection", "output lost"]
print("| kind | " + " | ".join(cols) + " |")
print("|---|" + "---:|" * len(cols))
tot = {c: 0 for c in cols}
for kind, s in stats.items():
    print("| %s | %s |" % (kind, " | ".join(str(s.get(c, 0)) for c in cols)))
    for c in cols:
        tot[c] += s.get(c, 0)
print("| all | %s |" % " | ".join(str(tot[c]) for c in cols))
shutil.rmtree(tmp, ignore_errors=True)
