"""Loading a 10 M-triangle mesh: veach (OBJ and binary PLY, each `bvh` setting) against
Mitsuba 3 (its `obj` and `ply` plugins, llvm_ad_rgb), side by side in one run. Not part of
`cargo test`; see the README's "Large meshes".

    python bench/load.py [--veach target/release/veach] [--triangles N] [--repeats R]

veach's figures come from `veach render MESH_SCENE --spp 1 --stats`: load (reading and checking
the files) and build (Embree) seconds and the process's peak RSS. Mitsuba's: the seconds of
`mi.load_dict` on a scene holding the mesh (its parser and its Embree build) and the peak RSS
of that process, less the peak of the same process loading an empty scene (Python, Dr.Jit
and LLVM). Each figure is the median of the repeats.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

from run import OUT, ROOT, terrain_scene

MITSUBA_LOAD = """
import resource, sys, time
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
kind, path = sys.argv[1], sys.argv[2]
start = time.time()
scene = {"type": "scene"}
if kind != "empty":
    scene["mesh"] = {"type": kind, "filename": path}
mi.load_dict(scene)
seconds = time.time() - start
print(seconds, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def veach_load(veach, scene, bvh):
    stats = os.path.join(OUT, "load-stats.json")
    command = [veach, "render", scene, "--spp", "1", "--bvh", bvh, "-o", os.path.join(OUT, "load.exr"), "--stats", stats]
    subprocess.run(command, check=True, capture_output=True)
    with open(stats) as f:
        record = json.load(f)
    load = record["load"]
    return load["read_seconds"], load["build_seconds"], record["peak_memory_bytes"]


def mitsuba_load(env, kind, path):
    result = subprocess.run([sys.executable, "-c", MITSUBA_LOAD, kind, path], capture_output=True, text=True, env=env)
    if result.returncode != 0:
        sys.exit(f"Mitsuba failed on {path}:\n{result.stderr}")
    seconds, peak = result.stdout.split()[-2:]
    return float(seconds), int(peak)


def median_of(runs):
    return [statistics.median(column) for column in zip(*runs)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--triangles", type=int, default=10_000_000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    name, obj_scene = terrain_scene(args.veach, args.triangles)
    obj = os.path.join(OUT, f"{name}.obj")
    ply = os.path.join(OUT, f"{name}.ply")
    if not os.path.exists(ply):
        subprocess.run([args.veach, "convert", obj, "-o", ply], check=True)
    with open(obj_scene) as f:
        ply_scene = obj_scene.replace(".toml", "-ply.toml")
        with open(ply_scene, "w") as out:
            out.write(f.read().replace(f"{name}.obj", f"{name}.ply"))
    size = {"OBJ": os.path.getsize(obj), "PLY": os.path.getsize(ply)}
    print(f"{name}: {args.triangles} triangles; OBJ {size['OBJ'] / 1e6:.0f} MB, binary PLY {size['PLY'] / 1e6:.0f} MB")
    print("| file | loader | load s | build s | total s | peak RSS MB |")
    print("|---|---|---|---|---|---|")
    for label, scene in [("OBJ", obj_scene), ("PLY", ply_scene)]:
        for bvh in ["fast", "balanced", "quality"]:
            read, build, peak = median_of([veach_load(args.veach, scene, bvh) for _ in range(args.repeats)])
            print(f"| {label} | veach, bvh = {bvh} | {read:.2f} | {build:.2f} | {read + build:.2f} | {peak / 1e6:.0f} |", flush=True)
    _, baseline = median_of([mitsuba_load(env, "empty", "") for _ in range(args.repeats)])
    for label, kind, path in [("OBJ", "obj", obj), ("PLY", "ply", ply)]:
        seconds, peak = median_of([mitsuba_load(env, kind, path) for _ in range(args.repeats)])
        print(f"| {label} | Mitsuba 3 llvm_ad_rgb | – | – | {seconds:.2f} | {(peak - baseline) / 1e6:.0f} (+{baseline / 1e6:.0f} empty) |", flush=True)


if __name__ == "__main__":
    main()
