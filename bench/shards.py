#!/usr/bin/env python3
"""The cost model of a render farm (docs/render-farm.md), measured on this machine.

Usage (after cargo build --release; needs GNU parallel):
  python3 bench/shards.py [ROUNDS]            # default 3 rounds; medians are reported

Env: SNELL (default target/release/snell), SPP (default 64), SHARDS (default 1,2,4,8),
SCENES (default the Cornell box of ../shared and scenes/bench/dragon_area.xml), JSON=FILE
to write the medians as JSON too.

For each scene, at its own resolution:
1. The fixed cost of one process: `snell render --spp 1 --threads 1 --stats`, its wall time
   split into loading (of which the BVH build, as --stats prints them), the 1-spp render, and
   the rest (process start, parsing the command line, writing the image, exit).
2. The cost of a sample: `snell render --spp SPP --threads 1 --stats`, rendering time / SPP
   (one sample of every pixel on one core), and the one-machine render on all cores (the
   baseline, `--threads` default).
3. For N in SHARDS: the frame as N shards run by GNU parallel (deploy/parallel/render.sh) on
   this machine's cores, min(N, cores) shards at a time with cores / min(N, cores) threads
   each, then `snell merge`: the wall time of it all, the merge alone (timed again on the kept
   parts), and the efficiency E(N) = one-machine time / sharded time (1 = no cost at all).
Rounds alternate the measurements, so a drift of the machine's speed hits all of them.
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)
cores = os.cpu_count() or 1


def timed(cmd, **kw):
    """Wall seconds and standard error of a command that must succeed."""
    start = time.perf_counter()
    result = subprocess.run(cmd, capture_output=True, text=True, **kw)
    wall = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"failed ({result.returncode}): {' '.join(cmd)}\n{result.stderr}")
    return wall, result.stderr


def stats(stderr):
    """loading, BVH build and rendering seconds from `snell render --stats`."""
    load = re.search(r"^loading\s+([\d.]+) s \(of which building the BVH ([\d.]+) s\)", stderr, re.M)
    rend = re.search(r"^rendering\s+([\d.]+) s", stderr, re.M)
    if not (load and rend):
        sys.exit(f"no --stats lines in:\n{stderr}")
    return float(load.group(1)), float(load.group(2)), float(rend.group(1))


def measure_round(snell, scene, spp, shard_counts, work, out):
    exr = os.path.join(work, "frame.exr")
    base = [snell, "render", scene, "--quiet", "-o", exr]

    # 1. One process at 1 spp on one thread: the fixed cost.
    wall, err = timed([snell, "render", scene, "--spp", "1", "--threads", "1", "--stats", "-o", exr])
    load, bvh, render1 = stats(err)
    out["fixed_wall"].append(wall)
    out["load"].append(load)
    out["bvh"].append(bvh)
    out["process"].append(wall - load - render1)

    # 2. The per-sample cost on one core, and the one-machine render on all cores.
    _, err = timed([snell, "render", scene, "--spp", str(spp), "--threads", "1", "--stats", "-o", exr])
    out["sample_1core"].append(stats(err)[2] / spp)
    wall, _ = timed(base + ["--spp", str(spp)])
    out["one_machine"].append(wall)

    # 3. N shards by GNU parallel on this machine, then the merge.
    for n in shard_counts:
        jobs = min(n, cores)
        threads = max(1, cores // jobs)
        parts = os.path.join(work, f"parts{n}")
        wall, _ = timed([os.path.join(repo, "deploy/parallel/render.sh"), "-j", str(jobs),
                         "-t", str(threads), "--keep-parts", "--parts", parts, scene, str(n),
                         os.path.join(work, f"sharded{n}.exr"), "--spp", str(spp)],
                        env=dict(os.environ, SNELL=snell))
        out[f"sharded_{n}"].append(wall)
        files = [os.path.join(parts, f"part_{k}.exr") for k in range(n)]
        merge_wall, _ = timed([snell, "merge", *files, "-o", os.path.join(work, "merged.exr")])
        out[f"merge_{n}"].append(merge_wall)
        out[f"part_bytes_{n}"].append(os.path.getsize(files[0]))
        for f in files:
            os.remove(f)


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    snell = os.path.abspath(os.environ.get("SNELL", os.path.join(repo, "target/release/snell")))
    spp = int(os.environ.get("SPP", "64"))
    shard_counts = [int(n) for n in os.environ.get("SHARDS", "1,2,4,8").split(",")]
    default = [os.path.join(repo, "../shared/scenes/mitsuba/cbox.xml"),
               os.path.join(repo, "scenes/bench/dragon_area.xml")]
    scenes = os.environ.get("SCENES", " ".join(default)).split()

    results = {}
    with tempfile.TemporaryDirectory(prefix="snell-shards-") as work:
        samples = {s: {} for s in scenes}
        for r in range(rounds):
            for scene in scenes:
                out = samples[scene]
                keys = ["fixed_wall", "load", "bvh", "process", "sample_1core", "one_machine"]
                keys += [f"{k}_{n}" for n in shard_counts for k in ("sharded", "merge", "part_bytes")]
                for k in keys:
                    out.setdefault(k, [])
                measure_round(snell, scene, spp, shard_counts, work, out)
            print(f"round {r + 1}/{rounds} done", file=sys.stderr)
        for scene in scenes:
            results[scene] = {k: statistics.median(v) for k, v in samples[scene].items()}

    print(f"{cores} cores, {spp} spp, medians of {rounds} rounds, {snell}")
    print()
    print("| scene | process start+exit | loading | of which BVH | fixed cost t0 | "
          "one sample of every pixel, 1 core | one-machine render |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for scene, m in results.items():
        name = os.path.relpath(scene, repo)
        print(f"| `{name}` | {m['process']:.3f} s | {m['load']:.3f} s | {m['bvh']:.3f} s | "
              f"{m['process'] + m['load']:.3f} s | {m['sample_1core']:.4f} s | {m['one_machine']:.2f} s |")
    print()
    print("| scene | N | shards at once x threads | wall, shards + merge | merge alone | "
          "part size | efficiency E(N) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for scene, m in results.items():
        name = os.path.relpath(scene, repo)
        for n in shard_counts:
            jobs = min(n, cores)
            wall = m[f"sharded_{n}"]
            print(f"| `{name}` | {n} | {jobs} x {max(1, cores // jobs)} | {wall:.2f} s | "
                  f"{m[f'merge_{n}']:.3f} s | {m[f'part_bytes_{n}'] / 1024:.0f} KiB | "
                  f"{m['one_machine'] / wall:.3f} |")
    if os.environ.get("JSON"):
        with open(os.environ["JSON"], "w") as f:
            json.dump({"cores": cores, "spp": spp, "rounds": rounds, "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
