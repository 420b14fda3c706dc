#!/usr/bin/env python3
"""Side-by-side benchmark: hipawo against Fast Downward (lama-first) and pyperplan on the
same tasks as flat PDDL, and Aries (an HTN planner) on them as HDDL: whole-process wall
times and plan lengths, in one run.

    benches/peers/run.sh            # makes the virtual environment, then runs this

Each task is a generated building (`cargo xtask gen-world`), goal Reported(cup). hipawo
plans the world file (binary `.hwb` by default, `--world-format json` for JSON); the peers plan the same task exported by `hipawo export-pddl`
(flat STRIPS, turns folded into moves, unit costs), and Aries its HDDL form (rooms >
spaces > nodes as compound tasks, `benches/peers/htn.py`). Times are whole processes (start to
exit, parsing included), the median of at least --reps runs, and of more for a fast
planner until its runs add up to --min-time seconds (at most --max-reps runs: a median
of three runs of a few milliseconds is at the mercy of one slow process start); a run
over --timeout seconds counts as a timeout. The table gives the number of runs. Writes a
Markdown table to stdout (and --out).
"""

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import json

SIZES = [  # (label, rooms, nodes per room)
    ("400 nodes", "4x4", "5x5"),
    ("1,600 nodes", "4x4", "10x10"),
    ("10,000 nodes", "10x10", "10x10"),
]


def run(cmd, timeout, cwd=None):
    """Runs cmd in its own process group (a timeout kills the planner's children too)."""
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=cwd, process_group=0)
    try:
        out, err = proc.communicate(timeout=timeout)
        return time.perf_counter() - t, subprocess.CompletedProcess(cmd, proc.returncode, out, err)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return None, None


def fd_driver():
    import up_fast_downward

    base = os.path.dirname(up_fast_downward.__file__)
    for root, _, files in os.walk(base):
        if "fast-downward.py" in files:
            return os.path.join(root, "fast-downward.py")
    raise SystemExit("fast-downward.py not found in " + base)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hipawo", required=True)
    ap.add_argument("--xtask", default="cargo xtask")
    ap.add_argument("--reps", type=int, default=3, help="least number of runs per planner and task")
    ap.add_argument("--min-time", type=float, default=1.0,
                    help="more runs, up to --max-reps, until a planner's runs add up to this many seconds")
    ap.add_argument("--max-reps", type=int, default=30)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--out")
    ap.add_argument("--seed", default="3")
    ap.add_argument("--only", help="comma-separated planner names (substrings) to run")
    ap.add_argument("--world-format", choices=["hwb", "json"], default="hwb",
                    help="the form of the world file hipawo reads (hwb: binary, the fastest to load)")
    a = ap.parse_args()
    fd = fd_driver()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, rooms, nodes in SIZES:
            world = os.path.join(tmp, f"w-{rooms}-{nodes}.{a.world_format}")
            subprocess.run(a.xtask.split() + ["gen-world", "--rooms", rooms, "--room-nodes", nodes,
                                              "--seed", a.seed, "--out", world], check=True, capture_output=True)
            pddl = os.path.join(tmp, f"pddl-{rooms}-{nodes}")
            subprocess.run([a.hipawo, "export-pddl", "--world", world, "--goal", "Reported(cup)", "--out", pddl],
                           check=True, capture_output=True)
            dom, prob = os.path.join(pddl, "domain.pddl"), os.path.join(pddl, "problem.pddl")
            planners = {
                "hipawo": ([a.hipawo, "plan", "--world", world, "--goal", "Reported(cup)", "--format", "json"], None),
                "fast-downward lama-first": ([sys.executable, fd, "--alias", "lama-first", dom, prob], "fd"),
                "pyperplan gbf hff": ([os.path.join(os.path.dirname(sys.executable), "pyperplan"), "-s", "gbf", "-H", "hff", dom, prob], "pp"),
                "aries (HDDL)": ([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "htn.py"),
                                  os.path.join(pddl, "domain.hddl"), os.path.join(pddl, "problem.hddl")], "htn"),
            }
            if a.only:
                keep = [k.strip() for k in a.only.split(",")]
                planners = {n: v for n, v in planners.items() if n == "hipawo" or any(k in n for k in keep)}
            for name, (cmd, kind) in planners.items():
                times, length = [], None
                while times is not None and (len(times) < a.reps or (
                        sum(times) < a.min_time and len(times) < a.max_reps)):
                    cwd = tempfile.mkdtemp(dir=tmp)
                    t, p = run(cmd, a.timeout, cwd=cwd)
                    if t is None or p.returncode not in (0,):
                        times = None
                        break
                    times.append(t)
                    if kind is None:
                        prims = json.loads(p.stdout)["primitives"]
                        length = sum(1 for x in prims if x["action"] != "Turn")
                    elif kind == "htn":
                        length = sum(1 for l in p.stdout.splitlines() if l.strip())
                    elif kind == "fd":
                        with open(os.path.join(cwd, "sas_plan")) as f:
                            length = sum(1 for l in f if l.startswith("("))
                    else:
                        with open(prob + ".soln") as f:
                            length = sum(1 for l in f if l.startswith("("))
                        os.remove(prob + ".soln")
                runs = 0 if times is None else len(times)
                rows.append((label, name, None if times is None else statistics.median(times), length, runs))
                print(f"{label:>14} {name:<26} {'timeout' if times is None else f'{statistics.median(times):.4f} s'} {length} ({runs} runs)",
                      file=sys.stderr)
    out = ["| task | planner | whole process (s, median) | runs | plan length (moves + recognise + speak) | × hipawo |",
           "|---|---|---:|---:|---:|---:|"]
    base = {r[0]: r[2] for r in rows if r[1] == "hipawo"}
    for label, name, t, length, runs in rows:
        ratio = "" if t is None or not base.get(label) else f"{t / base[label]:.0f}"
        shown = 'timeout' if t is None else (f'{t:.4f}' if t < 0.1 else f'{t:.3f}')
        out.append(f"| {label} | {name} | {shown} | {runs} | {length if length is not None else '–'} | {ratio} |")
    text = "\n".join(out) + "\n"
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
