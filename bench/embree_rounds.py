#!/usr/bin/env python3
"""Snell's BVH against Embree in alternating rounds, for a machine whose speed drifts.

Usage: python3 bench/embree_rounds.py [ROUNDS] [MESH_PREFIX] [SNELL_BINARY]
  ROUNDS        default 5
  MESH_PREFIX   default ../shared/bench/dragon_200k (needs .ply, .coh.rays, .inc.rays;
                .coh.hits / .inc.hits are used where they exist)
  SNELL_BINARY  default target/release/snell (build it with `cargo build --release` first)

Each round runs ../shared/bench/embree/run.sh on the mesh, then `snell bench rays --json` on its
coherent and its incoherent rays with 1 and 2 threads. Both sides of a round run within a minute
of each other, so their ratio is fair even when the machine's speed drifts between rounds.
Prints, per (rays, query, threads): both sides' median Mrays/s, the median of the rounds' ratios
Snell / Embree with their range, and the ratio of each side's best round; then the 2-thread
build times the same way.
"""
import json
import os
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def embree_round(prefix):
    run_sh = os.path.join(repo, "../shared/bench/embree/run.sh")
    out = subprocess.run([run_sh, prefix], capture_output=True, text=True, check=True).stdout
    trace, build = {}, None
    for line in out.splitlines():
        f = line.split("\t")
        if f[0] == "TRACE":
            rays = "coh" if f[4] == "coherent" else "inc"
            query = "closest" if f[5] == "i1" else "any"
            trace[(rays, query, int(f[6]))] = float(f[8])
        elif f[0] == "BUILD":
            build = float(f[6])
    return trace, build


def snell_round(binary, prefix):
    trace, build = {}, None
    for rays in ("coh", "inc"):
        cmd = [binary, "bench", "rays", "--mesh", prefix + ".ply",
               "--rays", f"{prefix}.{rays}.rays", "--threads", "1,2", "--json"]
        if os.path.exists(f"{prefix}.{rays}.hits"):
            cmd += ["--hits", f"{prefix}.{rays}.hits"]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("{"):
                j = json.loads(line)
                trace[(rays, j["query"], j["threads"])] = j["mrays_per_s"]
                if j["threads"] == 2:
                    build = j["build_ms"]
    return trace, build


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    prefix = sys.argv[2] if len(sys.argv) > 2 else os.path.join(repo, "../shared/bench/dragon_200k")
    binary = sys.argv[3] if len(sys.argv) > 3 else os.path.join(repo, "target/release/snell")
    results = []
    for r in range(rounds):
        print(f"round {r + 1} of {rounds}", file=sys.stderr)
        results.append((embree_round(prefix), snell_round(binary, prefix)))
    print(f"{rounds} rounds on {os.path.basename(prefix)}")
    print("| rays | query | threads | Embree Mrays/s | Snell Mrays/s | Snell / Embree, median of rounds (range) | best / best |")
    print("|---|---|---|---|---|---|---|")
    for key in sorted(results[0][0][0]):
        e = [er[0][key] for er, _ in results]
        s = [sr[0][key] for _, sr in results if key in sr[0]]
        ratios = [sr[0][key] / er[0][key] for er, sr in results if key in sr[0]]
        if not ratios:
            continue
        print("| %s | %s | %d | %.2f | %.2f | %.2f (%.2f-%.2f) | %.2f |" % (
            key[0], key[1], key[2], statistics.median(e), statistics.median(s),
            statistics.median(ratios), min(ratios), max(ratios), max(s) / max(e)))
    builds = [(er[1], sr[1]) for er, sr in results if er[1] and sr[1]]
    if builds:
        per_round = [e / s for e, s in builds]
        print("build, 2 threads: Embree %.1f ms, Snell %.1f ms (medians); Embree / Snell per round %.2f (%.2f-%.2f)" % (
            statistics.median(e for e, _ in builds), statistics.median(s for _, s in builds),
            statistics.median(per_round), min(per_round), max(per_round)))


if __name__ == "__main__":
    main()
