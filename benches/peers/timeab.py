#!/usr/bin/env python3
"""Whole-process times of one or more `hipawo` binaries planning the same task, run in
turn (A, B, A, B, ...) so that the machine's changes of speed fall on all of them alike.

    python3 benches/peers/timeab.py --world W.hwb --reps 21 BIN_A [BIN_B ...]

`BIN::WORLD` runs that binary on another world file (the same world in another form).
Prints the minimum and the median per binary, in milliseconds (spawn included).
"""
import argparse
import statistics
import subprocess
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world")
    ap.add_argument("--goal", default="Reported(cup)")
    ap.add_argument("--reps", type=int, default=21)
    ap.add_argument("binaries", nargs="+")
    args = ap.parse_args()
    times = {b: [] for b in args.binaries}
    for _ in range(args.reps):
        for b in args.binaries:
            binary, _, world = b.partition("::")
            start = time.perf_counter()
            subprocess.run(
                [binary, "plan", "--world", world or args.world, "--goal", args.goal,
                 "--format", "json"],
                stdout=subprocess.DEVNULL,
                check=True,
            )
            times[b].append(time.perf_counter() - start)
    for b, t in times.items():
        print(f"{b}: min {min(t) * 1000:.1f} ms, median {statistics.median(t) * 1000:.1f} ms")


if __name__ == "__main__":
    main()
