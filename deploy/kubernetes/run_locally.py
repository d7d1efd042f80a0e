#!/usr/bin/env python3
"""Run the pods of shards-job.yaml and merge-job.yaml on this machine, as a cluster would.

No cluster is needed: each container's command and arguments are read from the manifests and
run with /bin/sh, with the container's environment, JOB_COMPLETION_INDEX set to the pod's
index as Kubernetes sets it in an Indexed Job, and the shared volume's mount path (/frame)
mapped to a local folder. The shard pods run first (--parallelism at a time), then, once all
succeeded (what `kubectl wait --for=condition=Complete` waits for), the merge pod. This tests
the manifests' shell and the paths the pods agree on; the scheduling itself is Kubernetes'.

    python3 deploy/kubernetes/run_locally.py --snell target/release/snell \\
        --scene ../shared/scenes/mitsuba/cbox.xml --shards 4 \\
        --render-args "--width 64 --height 64 --spp 16" --frame /tmp/k8s-frame

--shards overrides both `completions` and SHARDS (they must agree in the manifests too);
--scene is copied to where the manifests' SCENE points, under the frame folder (a Mitsuba
scene's meshes must then sit beside it: copy its folder with --scene-dir instead). The final
image is the merge pod's OUTPUT, under the frame folder, or --output.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent


def load_job(path):
    """The Job of a manifest file, its one container and the volume mount path of `frame`."""
    with open(path) as f:
        job = yaml.safe_load(f)
    assert job["kind"] == "Job", f"{path}: not a Job"
    pod = job["spec"]["template"]["spec"]
    (container,) = pod["containers"]
    mounts = {m["name"]: m["mountPath"] for m in container.get("volumeMounts", [])}
    return job, container, mounts["frame"]


def pod_command(container, mount, frame, env_overrides, index=None):
    """argv and environment of the container's process, the mount path mapped to `frame`."""
    env = {e["name"]: e["value"] for e in container.get("env", [])}
    env.update(env_overrides)
    argv = list(container.get("command", [])) + list(container.get("args", []))

    # The mount path where it starts a path (not "/frame" inside "/frame/frame.png").
    at_mount = re.compile(r"(?<![\w./-])" + re.escape(mount) + r"(?![\w.-])")

    def local(text):
        return at_mount.sub(str(frame), text)

    process_env = dict(os.environ)
    process_env.update({k: local(v) for k, v in env.items()})
    if index is not None:
        process_env["JOB_COMPLETION_INDEX"] = str(index)
    return [local(a) for a in argv], process_env


def run_pod(name, argv, env, bin_dir):
    env = dict(env)
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    result = subprocess.run(argv, env=env, capture_output=True, text=True)
    status = "Succeeded" if result.returncode == 0 else f"Failed (exit {result.returncode})"
    print(f"pod {name}: {status}")
    for stream in (result.stdout, result.stderr):
        if stream.strip():
            print("  " + stream.strip().replace("\n", "\n  "))
    return result.returncode


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--snell", required=True, help="the snell binary the image would hold")
    parser.add_argument("--scene", required=True, help="a scene file, copied to the SCENE path")
    parser.add_argument("--scene-dir", help="copy this whole folder beside SCENE (meshes, textures)")
    parser.add_argument("--shards", type=int, help="N: overrides completions and SHARDS")
    parser.add_argument("--render-args", help="overrides RENDER_ARGS of the shard pods")
    parser.add_argument("--parallelism", type=int, default=2, help="pods at once (default 2)")
    parser.add_argument("--output", help="overrides the merge pod's OUTPUT (a local path)")
    parser.add_argument("--frame", help="the local folder for the volume (default: a temporary one)")
    parser.add_argument("--shards-job", default=str(HERE / "shards-job.yaml"))
    parser.add_argument("--merge-job", default=str(HERE / "merge-job.yaml"))
    args = parser.parse_args()

    shard_job, shard_container, shard_mount = load_job(args.shards_job)
    merge_job, merge_container, merge_mount = load_job(args.merge_job)
    if shard_job["spec"].get("completionMode") != "Indexed":
        sys.exit(f"{args.shards_job}: completionMode must be Indexed")
    completions = shard_job["spec"]["completions"]
    shards = args.shards or completions
    frame = Path(args.frame or tempfile.mkdtemp(prefix="snell-k8s-frame-")).resolve()
    frame.mkdir(parents=True, exist_ok=True)

    # The image: a folder holding `snell`, put first on the pods' PATH.
    bin_dir = Path(tempfile.mkdtemp(prefix="snell-k8s-image-"))
    (bin_dir / "snell").symlink_to(Path(args.snell).resolve())

    overrides = {"SHARDS": str(shards)}
    if args.render_args is not None:
        overrides["RENDER_ARGS"] = args.render_args
    shard_env = {e["name"]: e["value"] for e in shard_container["env"]}
    scene_in_pod = frame / Path(shard_env["SCENE"]).relative_to(shard_mount)
    scene_in_pod.parent.mkdir(parents=True, exist_ok=True)
    if args.scene_dir:
        shutil.copytree(args.scene_dir, scene_in_pod.parent, dirs_exist_ok=True)
    shutil.copyfile(args.scene, scene_in_pod)

    name = shard_job["metadata"]["name"]
    print(f"job {name}: Indexed, completions {shards}, parallelism {args.parallelism}")
    with ThreadPoolExecutor(max_workers=args.parallelism) as pool:
        codes = list(
            pool.map(
                lambda k: run_pod(
                    f"{name}-{k}",
                    *pod_command(shard_container, shard_mount, frame, overrides, index=k),
                    bin_dir,
                ),
                range(shards),
            )
        )
    if any(codes):
        print(f"job {name}: Failed; the merge Job is not applied")
        return 1
    print(f"job {name}: Complete")

    merge_name = merge_job["metadata"]["name"]
    merge_overrides = {"SHARDS": str(shards)}
    if args.output:
        merge_overrides["OUTPUT"] = str(Path(args.output).resolve())
    argv, env = pod_command(merge_container, merge_mount, frame, merge_overrides)
    code = run_pod(merge_name, argv, env, bin_dir)
    print(f"job {merge_name}: {'Complete' if code == 0 else 'Failed'}")
    if code == 0:
        print(f"output: {env['OUTPUT']}")
    shutil.rmtree(bin_dir)
    return code


if __name__ == "__main__":
    sys.exit(main())
