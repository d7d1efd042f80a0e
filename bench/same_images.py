#!/usr/bin/env python3
"""Two builds of snell render the same scenes and their EXR files are compared byte for byte:
the check that a change which should not change any image (a restructuring, a speed-up) did
not.

Usage:
  python3 bench/same_images.py OLD_BIN NEW_BIN

Each scene that both builds load is rendered at SPP (default 4) samples per pixel on 2
threads, with every integrator that applies (the scene's own, and `--integrator whitted`,
`path`, `direct`), to an EXR; then the two files are compared. Scenes: every TOML scene of
scenes/, every XML scene of scenes/bench/ and of ../shared/scenes/mitsuba/ (and its features/,
where they load), or those named in the env SCENES (comma-separated). Prints one line a render
and exits 1 if any differ.
"""
import glob
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def scenes():
    if os.environ.get("SCENES"):
        return os.environ["SCENES"].split(",")
    out = sorted(glob.glob(os.path.join(repo, "scenes", "*.toml")))
    out += sorted(glob.glob(os.path.join(repo, "scenes", "bench", "*.xml")))
    shared = os.path.join(repo, "..", "shared", "scenes", "mitsuba")
    out += sorted(glob.glob(os.path.join(shared, "*.xml")))
    out += sorted(glob.glob(os.path.join(shared, "features", "*.xml")))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    old, new = sys.argv[1:]
    spp = os.environ.get("SPP", "4")
    tmp = tempfile.mkdtemp(prefix="snell-same-")
    different, compared, skipped = 0, 0, 0
    for scene in scenes():
        name = os.path.relpath(scene, repo)
        for integrator in [None, "whitted", "path", "direct"]:
            outs = []
            for k, b in enumerate([old, new]):
                out = os.path.join(tmp, f"{k}.exr")
                cmd = [b, "render", scene, "-o", out, "--spp", spp, "--threads", "2", "--quiet"]
                if integrator:
                    cmd += ["--integrator", integrator]
                r = subprocess.run(cmd, capture_output=True, text=True)
                outs.append((r.returncode, out, r.stderr.strip().splitlines()[:1] if r.stderr else []))
            label = f"{name} [{integrator or 'own'}]"
            (rc0, f0, e0), (rc1, f1, e1) = outs
            if rc0 != 0 and rc1 != 0:
                skipped += 1
                if integrator is None:
                    print(f"skipped   {label}: neither build loads it ({e0})")
                break
            if rc0 != 0 or rc1 != 0:
                different += 1
                print(f"DIFFERENT {label}: exit {rc0} vs {rc1} {e0} {e1}")
                continue
            same = open(f0, "rb").read() == open(f1, "rb").read()
            compared += 1
            different += not same
            print(f"{'same     ' if same else 'DIFFERENT'} {label}")
    print(f"{compared} renders compared, {different} different, {skipped} scenes skipped")
    sys.exit(1 if different else 0)


if __name__ == "__main__":
    main()
