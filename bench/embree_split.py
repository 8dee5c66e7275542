"""Where each renderer's CPU goes, inside Embree and outside it, per pixel sample: rays of each
kind per pixel sample, lanes per Embree call, and CPU seconds inside and outside libembree3,
from the Embree shim (../shared/tools/embree-shim, an LD_PRELOAD library that counts every
Embree query) and `perf record -e cpu-clock`. `run.py` prints it for every row; alone:

    python bench/embree_split.py SCENE.toml SPP [--veach target/release/veach] [--threads N]

A ray's kind follows from its call: a coherent intersect is a camera ray, an occlusion query a
shadow ray, an incoherent intersect a BSDF ray (veach's go to its emitters' scene; Mitsuba's
to the whole scene).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHIM = os.path.join(ROOT, "..", "shared", "tools", "embree-shim")
PERIOD_NS = 250000


def build_shim(out_dir):
    """The shim, compiled from the shared tools into `out_dir`; None where they are absent."""
    source = os.path.join(SHIM, "shim.c")
    if not os.path.exists(source):
        return None
    library = os.path.join(out_dir, "libembree-shim.so")
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", "-o", library, source, "-ldl"], check=True)
    return library


def kind(entry):
    if "Occluded" in entry["func"]:
        return "shadow"
    return "camera" if entry["coherent"] else "bsdf"


def embree_calls(record):
    """Rays, calls and seconds inside Embree of each kind, from one shim JSON record."""
    kinds = {name: {"rays": 0, "calls": 0, "seconds": 0.0} for name in ("camera", "shadow", "bsdf")}
    for entry in record["entries"]:
        totals = kinds[kind(entry)]
        totals["rays"] += entry["lanes"]
        totals["calls"] += entry["calls"]
        totals["seconds"] += entry["seconds"]
    return kinds


def cpu_split(perf_data, first, last, work):
    """CPU seconds inside libembree3 and outside it (less the shim's own) within [first, last]."""
    windows = os.path.join(work, "windows.json")
    with open(windows, "w") as f:
        json.dump([["render", first, last]], f)
    result = subprocess.run([sys.executable, os.path.join(SHIM, "perf_split.py"), perf_data, str(PERIOD_NS), windows],
                            capture_output=True, text=True, check=True)
    window = json.loads(result.stdout)[0]
    return window["embree_s"], window["other_s"] + window["kernel_s"]


def perf_record(perf_data, command, env, shim):
    """Runs `command` under perf with the shim preloaded into it alone (not into perf)."""
    command = ["env", f"LD_PRELOAD={shim}"] + command
    record = ["perf", "record", "-q", "-e", "cpu-clock", "-c", str(PERIOD_NS), "-k", "CLOCK_MONOTONIC", "-o", perf_data, "--"]
    result = subprocess.run(record + command, capture_output=True, text=True, env=env)
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed under perf:\n{result.stderr}")
    return result.stdout


def summary(record, perf_data, pixel_samples, work):
    kinds = embree_calls(record)
    inside, outside = cpu_split(perf_data, record["first_ray_mono"], record["last_ray_mono"], work)
    return {
        "rays_per_pixel_sample": {k: v["rays"] / pixel_samples for k, v in kinds.items()},
        "lanes_per_call": {k: v["rays"] / v["calls"] if v["calls"] else 0.0 for k, v in kinds.items()},
        "ns_per_ray_inside": {k: 1e9 * v["seconds"] / v["rays"] if v["rays"] else 0.0 for k, v in kinds.items()},
        "embree_cpu_s": inside,
        "outside_cpu_s": outside,
        "outside_ns_per_pixel_sample": 1e9 * outside / pixel_samples,
    }


def veach_split(veach, scene, spp, threads, shim, pixel_samples):
    work = tempfile.mkdtemp(prefix="veach-split-")
    env = dict(os.environ, EMBREE_SHIM_OUT=os.path.join(work, "v.jsonl"))
    perf_data = os.path.join(work, "v.perf")
    perf_record(perf_data, [veach, "render", scene, "--spp", str(spp), "--threads", str(threads), "--method", "mis",
                            "--heuristic", "power", "--sampler", "independent", "-o", os.path.join(work, "v.exr")], env, shim)
    with open(env["EMBREE_SHIM_OUT"]) as f:
        record = json.loads(f.readlines()[-1])
    return summary(record, perf_data, pixel_samples, work)


def mitsuba_split(scene, spp, threads, shim, pixel_samples):
    """Mitsuba's second render of the scene (the first compiles its kernels)."""
    work = tempfile.mkdtemp(prefix="mitsuba-split-")
    env = dict(os.environ, EMBREE_SHIM_OUT=os.path.join(work, "m.jsonl"), EMBREE_SHIM_AT_EXIT="0",
               THREADS=str(threads))
    env.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    perf_data = os.path.join(work, "m.perf")
    perf_record(perf_data, [sys.executable, os.path.join(SHIM, "mitsuba_run.py"), scene, str(spp), "1", "split"], env, shim)
    with open(env["EMBREE_SHIM_OUT"]) as f:
        record = [json.loads(line) for line in f if line.strip()][-1]
    return summary(record, perf_data, pixel_samples, work)


def film_pixels(veach, scene, out):
    """The pixels a scene's film renders: its camera rays at one sample per pixel."""
    stats = os.path.join(out, "pixels.json")
    subprocess.run([veach, "render", scene, "--spp", "1", "-o", os.path.join(out, "pixels.exr"), "--stats", stats],
                   capture_output=True, check=True)
    with open(stats) as f:
        return json.load(f)["rays"]["camera"]


def cpu_line():
    """The CPU model and its widest vector extensions, for every figure printed."""
    with open("/proc/cpuinfo") as f:
        lines = f.read().splitlines()
    model = next((line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")), "unknown")
    flags = set(next((line.split(":", 1)[1].split() for line in lines if line.startswith("flags")), []))
    vectors = [name for name in ("avx2", "fma", "avx512f", "avx512bw", "avx512vl") if name in flags]
    return f"machine: {model}, {os.cpu_count()} cores, {' '.join(vectors)}"


def print_table(rows):
    """rows: (scene, spp, renderer, summary)."""
    print(f"{'scene':<14}{'spp':>6}  {'renderer':<9}{'rays/pixel sample cam/shd/bsdf':>32}{'lanes/call cam/shd/bsdf':>26}"
          f"{'Embree ns/ray cam/shd/bsdf':>30}{'Embree CPU s':>14}{'outside CPU s':>15}{'outside ns/pixel sample':>25}")
    for scene, spp, renderer, s in rows:
        triple = lambda d, f: "/".join(format(d[k], f) for k in ("camera", "shadow", "bsdf"))  # noqa: E731
        print(f"{scene:<14}{spp:>6}  {renderer:<9}{triple(s['rays_per_pixel_sample'], '.2f'):>32}"
              f"{triple(s['lanes_per_call'], '.1f'):>26}{triple(s['ns_per_ray_inside'], '.1f'):>30}"
              f"{s['embree_cpu_s']:>14.2f}{s['outside_cpu_s']:>15.2f}{s['outside_ns_per_pixel_sample']:>25.0f}", flush=True)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("scene")
    parser.add_argument("spp", type=int)
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    args = parser.parse_args()
    out = os.path.join(HERE, "out")
    os.makedirs(out, exist_ok=True)
    shim = build_shim(out)
    if shim is None:
        sys.exit(f"no Embree shim at {SHIM}")
    pixels = film_pixels(args.veach, args.scene, out)
    print(cpu_line(), flush=True)
    name = os.path.basename(os.path.dirname(os.path.abspath(args.scene)))
    print_table([(name, args.spp, "veach", veach_split(args.veach, args.scene, args.spp, args.threads, shim, pixels * args.spp)),
                 (name, args.spp, "Mitsuba", mitsuba_split(args.scene, args.spp, args.threads, shim, pixels * args.spp))])


if __name__ == "__main__":
    main()
