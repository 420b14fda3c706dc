#!/usr/bin/env python3
"""The Python module's cost over the command's: `world.plan()` timed end to end in Python,
beside `hipawo plan`'s in-library `wall_ms` on the same world, interleaved in blocks of
`--block` runs each (a plan timed right after a child process has exited runs slower while
the system reclaims the child's memory: a block keeps that to its first run on both sides).

    pip install ./crates/hipawo-py
    cargo xtask gen-world --rooms 10x10 --room-nodes 10x10 --seed 3 --out /tmp/10k.hwb
    python3 benches/python_overhead.py /tmp/10k.hwb [--runs 30] [--block 5]
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import time

import hipawo


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("world")
    ap.add_argument("--goal", default="Reported(cup)")
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--block", type=int, default=5)
    ap.add_argument("--hipawo", default=str(pathlib.Path(__file__).resolve().parents[1] / "target/release/hipawo"))
    a = ap.parse_args()
    world = hipawo.load_world(a.world)
    python, command = [], []
    while len(python) < a.runs:
        for _ in range(a.block):
            t = time.perf_counter()
            plan = world.plan(a.goal)
            python.append((time.perf_counter() - t) * 1000)
            assert plan.status == "found", plan.reason
        for _ in range(a.block):
            out = subprocess.run([a.hipawo, "plan", "--world", a.world, "--goal", a.goal, "--format", "json"],
                                 capture_output=True, text=True, check=False).stdout
            command.append(json.loads(out)["stats"]["wall_ms"])
    for name, v in [("python world.plan()", python), ("hipawo plan wall_ms", command)]:
        print(f"{name}: min {min(v):.2f} ms, median {statistics.median(v):.2f} ms")
    print(f"ratio: min {min(python) / min(command):.3f}, median {statistics.median(python) / statistics.median(command):.3f}")


if __name__ == "__main__":
    main()
