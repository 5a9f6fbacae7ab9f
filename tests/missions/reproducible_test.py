"""Scripted runs are reproducible: the same mission or test file (and --seed) gives the same
verdicts, the same numbers in its messages, the same transcript and the same run log, run after
run, with the gait cache cold, warm or off, and with `anguilla test -j 1` or `-j 2`, apart from
the wall-clock fields:

    wall_s (transcript lines, run log summary), solve_ms (run log period), the test lines'
    "(x.y s)", JUnit time attributes, cycle_cpu_* (real-time runs only), and the gait's
    source ("solved" or "cache": the gait itself, its j and every state after it, must be
    the same).

Each run has a HOME of its own (the cache under it), so "cold" means no gait solved before.

Usage: reproducible_test.py ANGUILLA SOURCE_DIR
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

anguilla, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
missions = os.path.join(source, "scripts", "missions")
tests = os.path.join(source, "tests", "missions")
work = tempfile.mkdtemp(prefix="anguilla_reproducible_")
WALL = {"wall_s", "solve_ms", "source", "cycle_cpu_us_median", "cycle_cpu_us_p99",
        "cycle_cpu_us_max"}
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message)


def run(args, home, expect_code=None):
    env = dict(os.environ, HOME=home)
    p = subprocess.run([anguilla] + args, cwd=work, env=env, capture_output=True, text=True,
                       timeout=600)
    if expect_code is not None and p.returncode != expect_code:
        fail(f"{' '.join(args)} exited {p.returncode}, expected {expect_code}:\n{p.stderr[-2000:]}")
    return p


def home(name):
    path = os.path.join(work, "home_" + name)
    os.makedirs(path, exist_ok=True)
    return path


def lines(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in WALL}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def compare(what, a, b):
    """Two JSON-lines files, line by line and field by field, wall-clock fields excepted."""
    la, lb = lines(a), lines(b)
    if len(la) != len(lb):
        fail(f"{what}: {len(la)} lines against {len(lb)}")
        return
    for n, (x, y) in enumerate(zip(la, lb), 1):
        if strip(x) != strip(y):
            keys = sorted(set(x) | set(y))
            diff = [k for k in keys if k not in WALL and x.get(k) != y.get(k)]
            fail(f"{what}: line {n} differs in {diff}: {json.dumps(x)[:300]} / {json.dumps(y)[:300]}")
            return
    print(f"ok: {what} ({len(la)} lines the same)")


def sources(path):
    return sorted({e["source"] for e in lines(path) if e.get("event") == "period"})


def text_without_times(s):
    return re.sub(r"\(\d+\.\d s\)", "(x s)", s)


# 1. A mission with a fault and the cache cold, warm and off.
square = os.path.join(missions, "square.lua")
mission_args = ["run", square, "--sim", "--fast", "--no-dds", "--seed", "11",
                "--fault", "emcy:3@60"]
runs = {}
for name, h, extra in [("cold", home("m"), []), ("warm", home("m"), []),
                       ("off", home("off"), ["--no-cache"])]:
    log, transcript = os.path.join(work, f"m_{name}.jsonl"), os.path.join(work, f"mt_{name}.jsonl")
    p = run(mission_args + extra + ["--log", log, "--transcript", transcript], h, expect_code=1)
    runs[name] = (log, transcript, p)
if sources(runs["cold"][0]) != ["solved"]:
    fail(f"cold cache: periods {sources(runs['cold'][0])}, expected all solved")
if sources(runs["warm"][0]) != ["cache"]:
    fail(f"warm cache: periods {sources(runs['warm'][0])}, expected all from the cache")
events = lines(runs["cold"][0])
injected = [e for e in events if e.get("event") == "injected"]
if len(injected) != 1 or abs(injected[0]["t"] - 60.0) > 0.005 + 1e-9 or injected[0]["t"] < 60.0:
    fail(f"the emcy at 60 s: injected {injected}")
for name in ["warm", "off"]:
    compare(f"square.lua run log, cache cold against {name}", runs["cold"][0], runs[name][0])
    compare(f"square.lua transcript, cache cold against {name}", runs["cold"][1], runs[name][1])
    if text_without_times(runs["cold"][2].stdout) != text_without_times(runs[name][2].stdout):
        fail(f"square.lua stdout, cold against {name}")

# 2. Test files with faults and disturbances: twice cold, once warm; -j 1 and -j 2; --seed.
files = [os.path.join(tests, "fault_timing_test.lua"), os.path.join(tests, "disturb_test.lua")]
outcomes = {}
for name, h, extra in [("a", home("ta"), ["-j", "1"]), ("b", home("tb"), ["-j", "1"]),
                       ("warm", home("ta"), ["-j", "1"]), ("j2", home("tj"), ["-j", "2"])]:
    transcript = os.path.join(work, f"t_{name}.jsonl")
    junit = os.path.join(work, f"t_{name}.xml")
    p = run(["test"] + files + extra + ["--seed", "5", "--transcript", transcript,
                                        "--junit", junit], h, expect_code=0)
    outcomes[name] = (transcript, junit, p)
    verdicts = re.findall(r"^(PASS|FAIL|ERROR) ", p.stdout, re.M)
    if not verdicts or set(verdicts) != {"PASS"}:
        fail(f"anguilla test {name}: verdicts {sorted(set(verdicts))}")
for name in ["b", "warm", "j2"]:
    compare(f"test transcript, run a against {name}", outcomes["a"][0], outcomes[name][0])
    if text_without_times(outcomes["a"][2].stdout) != text_without_times(outcomes[name][2].stdout):
        fail(f"anguilla test stdout, run a against {name}:\n{outcomes[name][2].stdout[-1500:]}")
    with open(outcomes["a"][1]) as fa, open(outcomes[name][1]) as fb:
        ja = re.sub(r'time="[^"]*"', 'time=""', fa.read())
        jb = re.sub(r'time="[^"]*"', 'time=""', fb.read())
    if ja != jb:
        fail(f"JUnit report, run a against {name}")
    else:
        print(f"ok: JUnit report, run a against {name}")

def test_lines(path, file_name):
    """The transcript lines of one test file's runs (seq left out: it counts other files too)."""
    out, inside = [], False
    for e in lines(path):
        if e.get("kind") == "mission" and e.get("event") == "start":
            inside = e.get("name") == file_name
        if inside:
            out.append({k: v for k, v in strip(e).items() if k != "seq"})
    return out


def disturb_alone(seed):
    """disturb_test.lua's transcript lines when it runs alone with --seed SEED."""
    path = os.path.join(work, f"t_alone_{seed}.jsonl")
    run(["test", files[1], "--seed", str(seed), "-j", "1", "--transcript", path],
        home(f"alone_{seed}"), expect_code=0)
    return test_lines(path, "disturb_test.lua")


# 3. With --seed, a test's lines do not depend on which other tests ran (disturb_test alone
# against after fault_timing_test in run a).
a_lines, alone_lines = test_lines(outcomes["a"][0], "disturb_test.lua"), disturb_alone(5)
if not a_lines or a_lines != alone_lines:
    fail(f"disturb_test.lua's lines alone ({len(alone_lines)}) differ from among others ({len(a_lines)})")
else:
    print(f"ok: disturb_test.lua alone and after another file ({len(a_lines)} lines the same)")

# 4. Another seed gives other noise (the seed is used): the tracker's fixes move the estimate.
if disturb_alone(6) == alone_lines:
    fail("--seed 6 gave the same transcript as --seed 5: the seed is not used")
else:
    print("ok: --seed 6 differs from --seed 5")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("reproducible: every comparison held")
