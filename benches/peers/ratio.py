#!/usr/bin/env python3
"""Distance of hipawo's Reported(cup) plan over the shortest round trip, on a world file.

    benches/peers/ratio.py WORLD.json [extra `hipawo plan` arguments]

Plans with target/release/hipawo, replays the plan with `hipawo validate` (which reports
the distance driven), and compares it with the shortest start -> cup -> start distance,
by Dijkstra over the world's edges (Euclidean lengths). Standard library only.
"""
import os, tempfile
import json, heapq, math, subprocess, sys
HIPAWO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../target/release/hipawo")
PLAN = os.path.join(tempfile.mkdtemp(), "plan.json")
w = json.load(open(sys.argv[1]))
idx = {n["name"]: i for i, n in enumerate(w["nodes"])}
xy = [(n["x"], n["y"]) for n in w["nodes"]]
adj = [[] for _ in xy]
for a, b in w["edges"]:
    i, j = idx[a], idx[b]
    d = math.dist(xy[i], xy[j])
    adj[i].append((j, d)); adj[j].append((i, d))
def dij(s):
    dist = [math.inf] * len(xy); dist[s] = 0; h = [(0, s)]
    while h:
        d, u = heapq.heappop(h)
        if d > dist[u]: continue
        for v, wgt in adj[u]:
            if d + wgt < dist[v]:
                dist[v] = d + wgt; heapq.heappush(h, (dist[v], v))
    return dist
start = idx[w["robot"]["node"]]
cup = idx[[o for o in w["objects"] if o["name"] == "cup"][0]["node"]]
best = 2 * dij(start)[cup]
args = [HIPAWO, "plan", "--world", sys.argv[1], "--goal", "Reported(cup)", "--format", "json"] + sys.argv[2:]
plan = subprocess.run(args, capture_output=True, text=True).stdout
open(PLAN, "w").write(plan)
v = subprocess.run([HIPAWO, "validate", "--world", sys.argv[1], "--plan", PLAN], capture_output=True, text=True).stdout.strip()
driven = float(v.split(",")[1].split("m driven")[0])
print(f"{sys.argv[1]}: {v}; shortest round trip {best:.2f} m; ratio {driven / best:.4f}")
