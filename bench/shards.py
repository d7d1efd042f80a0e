#!/usr/bin/env python3
"""The cost model of a render farm (docs/render-farm.md), measured on this machine.

Usage (after cargo build --release; needs GNU parallel):
  python3 bench/shards.py [ROUNDS]            # default 3 rounds; medians are reported
  python3 bench/shards.py --report FILE.json  # the tables again from a JSON= run's file
  python3 bench/shards.py --instructions      # the work of sharding in instructions (valgrind)

Env: SNELL (default target/release/snell), SPP (default 64), SHARDS (default 1,2,4,8),
SCENES (default the Cornell box of ../shared and scenes/bench/dragon_area.xml), JSON=FILE
to write the medians as JSON too; for the prediction (4. below): PREDICT_SPP (default
1024,16384), MACHINES (default 1,10,100), BANDWIDTH_MBPS (default 125, i.e. 1 Gbit/s: an
assumption, not measured here).

For each scene, at its own resolution:
1. The fixed cost of a process: `snell render --spp 1 --width 1 --height 1 --threads 1
   --stats`, its wall and CPU time, the wall time split into loading (of which the BVH build,
   as --stats prints them) and the rest (process start, hashing the scene's files, writing
   the image, exit).
2. A shard's fixed cost and the cost of a sample of every pixel: the line through the CPU
   times of `snell render --shard 0/1 --threads 1` at 1 and SPP spp (the fixed cost is all
   that a shard costs whatever its samples: the process, loading, the BVH, and what goes with
   the image's pixels, such as the part file); and the one-machine render on all cores (the
   baseline).
3. For N in SHARDS: the frame as N shards run by GNU parallel (deploy/parallel/render.sh) on
   this machine's cores, min(N, cores) shards at a time with cores / min(N, cores) threads
   each, then `snell merge`: the wall time of it all, the merge alone (timed again on the kept
   parts), and the efficiency E(N) = one-machine time / sharded time (1 = no cost at all),
   in wall time and in CPU time (user + system of every process, which other processes on a
   shared machine change much less).
4. The model of docs/render-farm.md with these figures: the wall time of one frame on P
   machines like this one, one shard each, and its efficiency.
Rounds alternate the measurements, so a drift of the machine's speed hits all of them.
"""
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)
cores = os.cpu_count() or 1


def children_cpu():
    """CPU seconds (user + system) of all the waited-for descendants so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd, **kw):
    """Wall seconds, CPU seconds (the command and every process it waited for) and standard
    error of a command that must succeed."""
    cpu0 = children_cpu()
    start = time.perf_counter()
    result = subprocess.run(cmd, capture_output=True, text=True, **kw)
    wall = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"failed ({result.returncode}): {' '.join(cmd)}\n{result.stderr}")
    return wall, children_cpu() - cpu0, result.stderr


def stats(stderr):
    """loading, BVH build and rendering seconds from `snell render --stats`."""
    load = re.search(r"^loading\s+([\d.]+) s \(of which building the BVH ([\d.]+) s\)", stderr, re.M)
    rend = re.search(r"^rendering\s+([\d.]+) s", stderr, re.M)
    if not (load and rend):
        sys.exit(f"no --stats lines in:\n{stderr}")
    return float(load.group(1)), float(load.group(2)), float(rend.group(1))


def pixels(snell, scene, work):
    """The scene's image size in pixels, from the summary line of a 1-spp render."""
    _, _, err = timed([snell, "render", scene, "--spp", "1", "-o", os.path.join(work, "size.exr")])
    w, h = re.search(r": (\d+)x(\d+) at", err).groups()
    return int(w) * int(h)


def fit(xs, ys):
    """a, b of the least-squares line y = a + b x."""
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return my - b * mx, b


def measure_round(snell, scene, spp, shard_counts, work, out):
    exr = os.path.join(work, "frame.exr")
    base = [snell, "render", scene, "--quiet", "-o", exr]

    # 1. The fixed cost of a process: one sample of a 1x1 image on one thread, so that all
    # but nothing of it is starting, reading the scene, building the BVH and exiting.
    wall, cpu1, err = timed([snell, "render", scene, "--spp", "1", "--width", "1", "--height", "1",
                             "--threads", "1", "--stats", "-o", exr])
    load, bvh, render1 = stats(err)
    out["fixed_wall"].append(wall)
    out["fixed_cpu"].append(cpu1)
    out["load"].append(load)
    out["bvh"].append(bvh)
    out["process"].append(wall - load - render1)

    # 2. A shard's cost against its samples, in CPU seconds (which other processes on the
    # machine change much less than they change wall times): the whole frame as one part
    # (--shard 0/1) on one core at 1 and at SPP samples per pixel. The line through them:
    # CPU = fixed + spp x sample, where `fixed` is all that a shard costs whatever its samples
    # (the process, loading, the BVH, and what goes with the image's pixels: the film, the
    # part's file), and `sample` the cost of one sample of every pixel.
    part = os.path.join(work, "part.exr")
    one_part = [snell, "render", scene, "--shard", "0/1", "--threads", "1", "--quiet", "-o", part]
    _, cpu_p1, _ = timed(one_part + ["--spp", "1"])
    _, cpu_ps, _ = timed(one_part + ["--spp", str(spp)])
    sample = (cpu_ps - cpu_p1) / (spp - 1)
    out["cpu_sample"].append(sample)
    out["cpu_shard_fixed"].append(cpu_p1 - sample)
    wall, cpu, _ = timed(base + ["--spp", str(spp)])
    out["one_machine"].append(wall)
    out["one_machine_cpu"].append(cpu)

    # 3. N shards by GNU parallel on this machine, then the merge.
    for n in shard_counts:
        jobs = min(n, cores)
        threads = max(1, cores // jobs)
        parts = os.path.join(work, f"parts{n}")
        wall, cpu, _ = timed([os.path.join(repo, "deploy/parallel/render.sh"), "-j", str(jobs),
                         "-t", str(threads), "--keep-parts", "--parts", parts, scene, str(n),
                         os.path.join(work, f"sharded{n}.exr"), "--spp", str(spp)],
                        env=dict(os.environ, SNELL=snell))
        out[f"sharded_{n}"].append(wall)
        out[f"sharded_cpu_{n}"].append(cpu)
        files = [os.path.join(parts, f"part_{k}.exr") for k in range(n)]
        merge_wall, merge_cpu, _ = timed([snell, "merge", *files, "-o", os.path.join(work, "merged.exr")])
        out[f"merge_{n}"].append(merge_wall)
        out[f"merge_cpu_{n}"].append(merge_cpu)
        out[f"part_bytes_{n}"].append(os.path.getsize(files[0]))
        for f in files:
            os.remove(f)


def measure(rounds):
    snell = os.path.abspath(os.environ.get("SNELL", os.path.join(repo, "target/release/snell")))
    spp = int(os.environ.get("SPP", "64"))
    shard_counts = [int(n) for n in os.environ.get("SHARDS", "1,2,4,8").split(",")]
    default = [os.path.join(repo, "../shared/scenes/mitsuba/cbox.xml"),
               os.path.join(repo, "scenes/bench/dragon_area.xml")]
    scenes = os.environ.get("SCENES", " ".join(default)).split()

    results = {}
    loads = []
    with tempfile.TemporaryDirectory(prefix="snell-shards-") as work:
        samples = {s: {} for s in scenes}
        for r in range(rounds):
            for scene in scenes:
                out = samples[scene]
                keys = ["fixed_wall", "fixed_cpu", "load", "bvh", "process", "cpu_sample",
                        "cpu_shard_fixed", "one_machine", "one_machine_cpu"]
                keys += [f"{k}_{n}" for n in shard_counts
                         for k in ("sharded", "sharded_cpu", "merge", "merge_cpu", "part_bytes")]
                for k in keys:
                    out.setdefault(k, [])
                measure_round(snell, scene, spp, shard_counts, work, out)
            loads.append(os.getloadavg()[0])
            print(f"round {r + 1}/{rounds} done, load average {loads[-1]:.1f}", file=sys.stderr)
        for scene in scenes:
            results[scene] = {k: statistics.median(v) for k, v in samples[scene].items()}
            results[scene]["pixels"] = pixels(snell, scene, work)
    return {"cores": cores, "spp": spp, "rounds": rounds, "snell": snell, "shards": shard_counts,
            "load_averages": loads, "results": {os.path.relpath(k, repo): v for k, v in results.items()}}


def predict(m, cores_per_machine, spp, machines, bandwidth):
    """Wall seconds of a frame of `spp` samples on `machines` machines of `cores_per_machine`
    cores, one shard each, by the model of docs/render-farm.md, and the parts of that time."""
    fixed = m["cpu_shard_fixed"]
    render = spp * m["cpu_sample"] / (machines * cores_per_machine)
    merge_a, merge_b = m["fit_merge_cpu"]
    merge = merge_a + machines * merge_b if machines > 1 else 0.0
    part_bytes = m[f"part_bytes_{max(data_shards(m))}"]
    transfer = machines * part_bytes / (bandwidth * 1e6) if machines > 1 else 0.0
    return fixed + render + merge + transfer, fixed, render, merge, transfer


def data_shards(m):
    return sorted(int(k.split("_")[1]) for k in m if k.startswith("sharded_") and "cpu" not in k)


def report(data):
    spp = data["spp"]
    shard_counts = data["shards"]
    results = data["results"]
    print(f"{data['cores']} cores, {spp} spp, medians of {data['rounds']} rounds, {data['snell']}; "
          f"load average after each round: {', '.join(f'{x:.1f}' for x in data['load_averages'])}")
    print()
    print("A process that renders a 1x1 image (start, load, BVH, exit):")
    print()
    print("| scene | wall | of which loading | of which BVH | of which the rest | CPU |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, m in results.items():
        print(f"| `{name}` | {m['fixed_wall']:.3f} s | {m['load']:.3f} s | {m['bvh']:.3f} s | "
              f"{m['process']:.3f} s | {m['fixed_cpu']:.3f} s |")
    print()
    print(f"A shard of the whole image (--shard 0/1, one thread) at 1 and {spp} spp, CPU:")
    print()
    print("| scene | pixels | fixed cost of a shard | of which the 1x1 process | "
          "one sample of every pixel | one-machine render, wall (CPU) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, m in results.items():
        print(f"| `{name}` | {m['pixels']} | {m['cpu_shard_fixed']:.3f} s | {m['fixed_cpu']:.3f} s | "
              f"{m['cpu_sample']:.4f} s | {m['one_machine']:.2f} s ({m['one_machine_cpu']:.2f} s) |")
    print()
    print("| scene | N | shards at once x threads | wall, shards + merge | CPU, shards + merge | "
          "merge alone, wall (CPU) | part size | E(N), wall | E(N), CPU |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, m in results.items():
        for n in shard_counts:
            jobs = min(n, data["cores"])
            wall = m[f"sharded_{n}"]
            cpu = m[f"sharded_cpu_{n}"]
            print(f"| `{name}` | {n} | {jobs} x {max(1, data['cores'] // jobs)} | {wall:.2f} s | "
                  f"{cpu:.2f} s | {m[f'merge_{n}']:.3f} s ({m[f'merge_cpu_{n}']:.3f} s) | "
                  f"{m[f'part_bytes_{n}'] / 1024:.0f} KiB | {m['one_machine'] / wall:.3f} | "
                  f"{m['one_machine_cpu'] / cpu:.3f} |")
    print()
    print("Least-squares lines through the N = " + ", ".join(map(str, shard_counts)) + " runs:")
    for name, m in results.items():
        a, b = fit(shard_counts, [m[f"sharded_cpu_{n}"] for n in shard_counts])
        ma, mb = fit(shard_counts, [m[f"merge_cpu_{n}"] for n in shard_counts])
        m["fit_cpu"] = [a, b]
        m["fit_merge_cpu"] = [ma, mb]
        print(f"- `{name}`: CPU of shards + merge = {a:.2f} s + N x {b:.3f} s; "
              f"CPU of the merge = {ma:.3f} s + N x {mb:.4f} s")

    # The model's prediction for farms of machines like this one.
    bandwidth = float(os.environ.get("BANDWIDTH_MBPS", "125"))
    predict_spp = [int(x) for x in os.environ.get("PREDICT_SPP", "1024,16384").split(",")]
    machines = [int(x) for x in os.environ.get("MACHINES", "1,10,100").split(",")]
    print()
    print(f"Predicted wall time of one frame on P machines of {data['cores']} cores, one shard "
          f"each, parts sent to the merging machine at {bandwidth:g} MB/s:")
    print()
    print("| scene | spp | P | shard's fixed cost | its samples | merge | parts' transfer | "
          "frame | speed-up | efficiency |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, m in results.items():
        for s in predict_spp:
            one = predict(m, data["cores"], s, 1, bandwidth)[0]
            for p in machines:
                t, fixed, render, merge, transfer = predict(m, data["cores"], s, p, bandwidth)
                print(f"| `{name}` | {s} | {p} | {fixed:.2f} s | {render:.2f} s | {merge:.2f} s | "
                      f"{transfer:.2f} s | {t:.2f} s | {one / t:.1f} | {one / t / p:.2f} |")


def instructions(cmd):
    """Instructions the command executes (valgrind's cachegrind, no cache simulation): the
    same count on every run, whatever else the machine is doing."""
    result = subprocess.run(["valgrind", "--tool=cachegrind", "--cache-sim=no", "--branch-sim=no",
                             "--cachegrind-out-file=/dev/null", *cmd], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"failed ({result.returncode}): {' '.join(cmd)}\n{result.stderr}")
    return int(re.search(r"I\s+refs:\s+([\d,]+)", result.stderr).group(1).replace(",", ""))


def count_instructions():
    """The work of sharding, in instructions: a 1x1 process, whole-image shards at 1 and 4
    spp, and every shard of a frame of SPP_INSTR (default 8) spp in N = SHARDS shards, each on
    one thread in one pass (--pass-samples), with the merge of its parts."""
    snell = os.path.abspath(os.environ.get("SNELL", os.path.join(repo, "target/release/snell")))
    spp = int(os.environ.get("SPP_INSTR", "8"))
    shard_counts = [int(n) for n in os.environ.get("SHARDS", "1,2,4,8").split(",")]
    default = [os.path.join(repo, "../shared/scenes/mitsuba/cbox.xml"),
               os.path.join(repo, "scenes/bench/dragon_area.xml")]
    scenes = os.environ.get("SCENES", " ".join(default)).split()
    with tempfile.TemporaryDirectory(prefix="snell-shards-instr-") as work, \
            ThreadPoolExecutor(max_workers=cores) as pool:
        print(f"Instructions (valgrind --tool=cachegrind), one thread a process; the frame at {spp} spp:")
        print()
        print("| scene | 1x1 process | whole-image shard, fixed | a sample of every pixel | N | "
              "shards | merge | all | work against N = 1 |")
        print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for scene in scenes:
            name = os.path.relpath(scene, repo)
            # One pass of all the samples: under valgrind, which runs far slower than the
            # machine, passes sized by the clock would be one sample each.
            render = [snell, "render", scene, "--threads", "1", "--quiet", "--pass-samples", "1024"]
            proc, i1, i4 = pool.map(instructions, [
                render + ["--spp", "1", "--width", "1", "--height", "1", "-o", f"{work}/a.exr"],
                render + ["--spp", "1", "--shard", "0/1", "-o", f"{work}/b.exr"],
                render + ["--spp", "4", "--shard", "0/1", "-o", f"{work}/c.exr"]])
            sample = (i4 - i1) / 3
            fixed = i1 - sample
            base = None
            for n in shard_counts:
                parts = [f"{work}/{n}_{k}.exr" for k in range(n)]
                shards = sum(pool.map(instructions, [
                    render + ["--spp", str(spp), "--shard", f"{k}/{n}", "-o", parts[k]]
                    for k in range(n)]))
                merge = instructions([snell, "merge", *parts, "-o", f"{work}/m.exr", "--quiet"])
                total = shards + merge
                base = base or total
                print(f"| `{name}` | {proc / 1e9:.3f} G | {fixed / 1e9:.3f} G | {sample / 1e9:.3f} G | "
                      f"{n} | {shards / 1e9:.2f} G | {merge / 1e9:.3f} G | {total / 1e9:.2f} G | "
                      f"{total / base:.3f} |")
                for f in parts:
                    os.remove(f)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--instructions":
        count_instructions()
        return
    if len(sys.argv) > 2 and sys.argv[1] == "--report":
        with open(sys.argv[2]) as f:
            report(json.load(f))
        return
    data = measure(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
    if os.environ.get("JSON"):
        with open(os.environ["JSON"], "w") as f:
            json.dump(data, f, indent=1)
    report(data)


if __name__ == "__main__":
    main()
