#!/usr/bin/env python3
"""Two or more builds of snell against each other, in alternation, for a machine whose speed
drifts: the A/B measurement behind the percentages in commit messages and code comments.

Usage:
  python3 bench/ab.py rays ROUNDS BIN [BIN ...]      # bench rays, 1 thread
  python3 bench/ab.py render ROUNDS BIN [BIN ...]    # snell render, 1 thread
  python3 bench/ab.py floor ROUNDS BIN [BIN ...]     # a render's rays traced alone

Build each version first and copy its binary aside, e.g.
  git stash; cargo build --release; cp target/release/snell /tmp/snell_old; git stash pop
  cargo build --release; python3 bench/ab.py rays 6 /tmp/snell_old target/release/snell

`rays` traces MESH.coh.rays and MESH.inc.rays (env MESH, default ../shared/bench/dragon_200k;
RAYS=coh,inc picks the sets; THREADS, default 1) with 2 timed passes a round, and prints per
binary and query the best and the median Mrays/s over the rounds. `render` renders each scene
(env SCENES, default the Cornell box and scenes/bench/dragon_area.xml, at SPP=16 samples per
pixel, with the scenes' samplers or SAMPLER) and prints the fastest render time and its ratio to the first binary's.
`floor` times each scene's render rays traced alone (`bench render --floor --floor-snell-only`,
at SPP=16, THREADS=2, the same SCENES) and prints per scene and query (closest hit, shadow) the
fastest time and its ratio to the first binary's.
"""
import json
import os
import re
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def rays(rounds, bins):
    mesh = os.environ.get("MESH", os.path.join(repo, "../shared/bench/dragon_200k"))
    sets = os.environ.get("RAYS", "coh,inc").split(",")
    threads = os.environ.get("THREADS", "1")
    res = {b: {} for b in bins}
    for _ in range(rounds):
        for b in bins:
            for r in sets:
                cmd = [b, "bench", "rays", "--mesh", mesh + ".ply", "--rays", f"{mesh}.{r}.rays",
                       "--threads", threads, "--passes", "2", "--builds", "1", "--json"]
                out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
                for line in out.splitlines():
                    if line.startswith("{"):
                        j = json.loads(line)
                        res[b].setdefault(f"{r}/{j['query']}", []).append(j["mrays_per_s"])
    for b in bins:
        cells = (f"{k} best {max(v):.3f} med {statistics.median(v):.3f}"
                 for k, v in sorted(res[b].items()))
        print(f"{b:<28}", "  ".join(cells))


def render(rounds, bins):
    default = [os.path.join(repo, "../shared/scenes/mitsuba/cbox.xml"),
               os.path.join(repo, "scenes/bench/dragon_area.xml")]
    scenes = os.environ.get("SCENES", " ".join(default)).split()
    spp = os.environ.get("SPP", "16")
    sampler = os.environ.get("SAMPLER")
    best = {}
    for _ in range(rounds):
        for b in bins:
            for s in scenes:
                cmd = [b, "render", s, "-o", "/tmp/snell-ab.exr", "--spp", spp, "--threads", "1",
                       "--stats", "-q"] + (["--sampler", sampler] if sampler else [])
                out = subprocess.run(cmd, capture_output=True, text=True, check=True)
                t = float(re.search(r"rendering\s+([0-9.]+) s", out.stdout + out.stderr).group(1))
                best[(b, s)] = min(best.get((b, s), float("inf")), t)
    for s in scenes:
        base = best[(bins[0], s)]
        for b in bins:
            t = best[(b, s)]
            print(f"{os.path.basename(s):<16} {b:<28} {t:.3f} s  speed {base / t:.3f}")


def floor(rounds, bins):
    default = [os.path.join(repo, "../shared/scenes/mitsuba/cbox.xml"),
               os.path.join(repo, "scenes/bench/dragon_area.xml")]
    scenes = os.environ.get("SCENES", " ".join(default)).split()
    spp = os.environ.get("SPP", "16")
    threads = os.environ.get("THREADS", "2")
    best = {}
    for _ in range(rounds):
        for b in bins:
            for s in scenes:
                cmd = [b, "bench", "render", s, "--floor", "--floor-snell-only", "--repeats", "3",
                       "--spp", spp, "--threads", threads]
                out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
                m = re.search(r"alone: Snell [0-9.]+ s \(closest ([0-9.]+), shadow ([0-9.]+)\)", out)
                for query, t in zip(("closest", "shadow"), map(float, m.groups())):
                    best[(b, s, query)] = min(best.get((b, s, query), float("inf")), t)
    for s in scenes:
        for query in ("closest", "shadow"):
            base = best[(bins[0], s, query)]
            for b in bins:
                t = best[(b, s, query)]
                print(f"{os.path.basename(s):<16} {query:<8} {b:<28} {t:.4f} s  speed {base / t:.3f}")


def main():
    if len(sys.argv) < 4 or sys.argv[1] not in ("rays", "render", "floor"):
        sys.exit(__doc__)
    {"rays": rays, "render": render, "floor": floor}[sys.argv[1]](int(sys.argv[2]), sys.argv[3:])


if __name__ == "__main__":
    main()
