#!/usr/bin/env python3
"""A ray file split by the reference's closest hits, to see where a difference against Embree
comes from: the rays that hit something, and the rays that miss everything.

Usage: python3 bench/split_hits.py [RAYS_PREFIX] [OUT_DIR]     (needs numpy)
  RAYS_PREFIX  default ../shared/bench/dragon_200k.coh (needs .rays and .hits)
  OUT_DIR      default /tmp/split
then:  python3 bench/embree_rounds.py 3 OUT_DIR/d

Writes OUT_DIR/d.coh.rays (the rays that miss), OUT_DIR/d.inc.rays (the rays that hit) and the
link OUT_DIR/d.ply to the mesh, so that bench/embree_rounds.py, which takes a mesh with a
coherent and an incoherent ray file, measures both halves: in its table `coh` is then the rays
that miss and `inc` the rays that hit. Formats as ../shared/bench/README.md says.
"""
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(here)


def main():
    prefix = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        repo, "../shared/bench/dragon_200k.coh")
    out = sys.argv[2] if len(sys.argv) > 2 else "/tmp/split"
    rays = np.fromfile(prefix + ".rays", dtype=np.float32).reshape(-1, 6)
    hits = np.fromfile(prefix + ".hits", dtype=np.uint32).reshape(-1, 2)
    if len(rays) != len(hits):
        sys.exit(f"{prefix}: {len(rays)} rays but {len(hits)} hits")
    hit = hits[:, 0] != 0xFFFFFFFF
    os.makedirs(out, exist_ok=True)
    rays[~hit].tofile(os.path.join(out, "d.coh.rays"))
    rays[hit].tofile(os.path.join(out, "d.inc.rays"))
    # the mesh: PREFIX without its ray set's suffix (dragon_200k.coh -> dragon_200k.ply)
    mesh = os.path.abspath(prefix.rsplit(".", 1)[0] + ".ply")
    link = os.path.join(out, "d.ply")
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(mesh, link)
    print(f"{out}: {int((~hit).sum())} rays that miss (d.coh.rays), "
          f"{int(hit.sum())} that hit (d.inc.rays), mesh {mesh}")


if __name__ == "__main__":
    main()
