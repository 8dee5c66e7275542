"""Error per second of veach's samplers against Mitsuba 3's, side by side in one run. Not part
of `cargo test`; see the README's "Samplers against Mitsuba 3".

    python bench/samplers.py [--veach target/release/veach] [--spp 64,1024] [--scenes a,b]

Every scene renders twice per sampler, with seeds 0 and 1. relMSE is that of one image,
estimated from the pair without a reference: mean over pixels and channels of
(a − b)² / (2 ((a + b)² / 4 + 0.01)). Seconds are render seconds in-process: veach's `--stats`
seconds; Mitsuba's `mi.render` up to `dr.eval(image); dr.sync_thread()`, its JIT included. The
two seeds' seconds are averaged. Efficiency is 1 / (relMSE × seconds). Mitsuba runs `direct`
with 1 emitter + 1 BSDF sample, veach `mis` 1 + 1 with the power heuristic.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "out", "samplers")
sys.path.insert(0, HERE)

MITSUBA_SAMPLERS = ["independent", "stratified", "multijitter", "orthogonal", "ldsampler"]
BUNDLED = ["cornell-box", "point-light", "tiny-light", "big-light", "many-lights"]


def relative_mse(a, b):
    mean = (a + b) / 2
    return float(np.mean((a - b) ** 2 / (2 * (mean * mean + 0.01))))


def machine():
    model = "unknown CPU"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    with open("/proc/cpuinfo") as f:
        flags = f.read()
    isa = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE"
    return f"{model}, {isa}, {os.cpu_count()} cores, {platform.system()}"


def veach_pair(veach, scene, name, spp, sampler, threads):
    images, seconds = [], []
    for seed in (0, 1):
        out = os.path.join(OUT, f"{name}-{spp}-veach-{sampler}-{seed}.exr")
        stats = out.replace(".exr", ".json")
        command = [veach, "render", scene, "--spp", str(spp), "--seed", str(seed), "--sampler", sampler,
                   "--method", "mis", "--heuristic", "power", "--light-samples", "1", "--bsdf-samples", "1",
                   "--threads", str(threads), "-o", out, "--stats", stats]
        subprocess.run(command, check=True, capture_output=True)
        with open(stats) as f:
            seconds.append(json.load(f)["seconds"])
        images.append(read_exr(out))
    return images, seconds


def read_exr(path):
    import mitsuba as mi

    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def mitsuba_pair(description, spp, sampler):
    import drjit as dr
    import mitsuba as mi

    description["sensor"]["sampler"] = {"type": sampler, "sample_count": spp}
    scene = mi.load_dict(description)
    taken = scene.sensors()[0].sampler().sample_count()
    images, seconds = [], []
    for seed in (0, 1):
        start = time.perf_counter()
        image = mi.render(scene, spp=taken, seed=seed)
        dr.eval(image)
        dr.sync_thread()
        seconds.append(time.perf_counter() - start)
        images.append(np.array(image, dtype=np.float64)[..., :3])
    return images, seconds, taken


def scenes(args):
    from run import terrain_scene

    chosen = args.scenes.split(",") if args.scenes else BUNDLED + ["terrain-1m"]
    for name in chosen:
        if name == "terrain-1m":
            yield terrain_scene(args.veach, 1_000_000)
        else:
            yield name, os.path.join(ROOT, "scenes", name, "scene.toml")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--spp", default="64,1024")
    parser.add_argument("--scenes", default="")
    parser.add_argument("--veach-samplers", default="independent,sobol,zsobol")
    parser.add_argument("--mitsuba-samplers", default=",".join(MITSUBA_SAMPLERS))
    parser.add_argument("--default", default="zsobol", help="the veach sampler the last column rates")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    os.environ["DRJIT_NUM_THREADS"] = str(args.threads)
    import mitsuba as mi

    mi.set_variant("llvm_ad_rgb")
    from mitsuba_scene import Unsupported, convert

    print(f"machine: {machine()}; threads {args.threads}; Mitsuba {mi.__version__} llvm_ad_rgb")
    print(f"{'scene':<13}{'spp':>5}  {'renderer sampler':<24}{'relMSE':>10}{'seconds':>9}{'efficiency':>12}")
    rows = []
    for name, scene in scenes(args):
        for spp in (int(s) for s in args.spp.split(",")):
            try:
                description, _ = convert(scene, spp, OUT)
            except Unsupported as reason:
                print(f"{name:<13}{spp:>5}  Mitsuba cannot render it: {reason}")
                description = None
            results = {}
            for sampler in args.veach_samplers.split(","):
                images, seconds = veach_pair(args.veach, scene, name, spp, sampler, args.threads)
                results[f"veach {sampler}"] = (relative_mse(*images), float(np.mean(seconds)), spp)
            for sampler in args.mitsuba_samplers.split(",") if description and args.mitsuba_samplers else []:
                images, seconds, taken = mitsuba_pair(description, spp, sampler)
                results[f"mitsuba {sampler}"] = (relative_mse(*images), float(np.mean(seconds)), taken)
            for label, (error, seconds, taken) in results.items():
                shown = label if taken == spp else f"{label} ({taken})"
                print(f"{name:<13}{spp:>5}  {shown:<24}{error:>10.3e}{seconds:>9.3f}{1 / (error * seconds):>12.4g}",
                      flush=True)
            efficiency = {k: 1 / (e * s) for k, (e, s, _) in results.items()}
            mitsuba_best = max((v for k, v in efficiency.items() if k.startswith("mitsuba")), default=None)
            ratio = efficiency[f"veach {args.default}"] / mitsuba_best if mitsuba_best else None
            if ratio:
                print(f"{name:<13}{spp:>5}  veach {args.default} ÷ Mitsuba's best: {ratio:.2f}×", flush=True)
            rows.append({"scene": name, "spp": spp, "results": results, "ratio": ratio})
            with open(os.path.join(OUT, "results.json"), "w") as f:
                json.dump({"machine": machine(), "rows": rows}, f, indent=1)
    with open(os.path.join(OUT, "table.md"), "w") as f:
        f.write(markdown_table(rows, args.default))
    chart(rows)


def markdown_table(rows, default):
    """Per scene and spp: relMSE / seconds of each sampler, and veach's default against Mitsuba's
    best by efficiency, split into its error ratio and its time ratio."""
    veach = sorted({k for r in rows for k in r["results"] if k.startswith("veach")})
    header = ["scene", "spp", "Mitsuba's best", *veach, f"veach {default} ÷ best: efficiency (error × time)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        results = r["results"]
        cells = [f"`{r['scene']}`", str(r["spp"])]
        mitsuba = {k: v for k, v in results.items() if k.startswith("mitsuba")}
        mine = results[f"veach {default}"]
        if mitsuba:
            best = max(mitsuba, key=lambda k: 1 / (mitsuba[k][0] * mitsuba[k][1]))
            e, t, taken = mitsuba[best]
            cells.append(f"`{best.split()[1]}`{'' if taken == r['spp'] else f' ({taken})'}: {e:.2e} / {t:.2f} s")
        else:
            cells.append("–")
        cells += [f"{results[k][0]:.2e} / {results[k][1]:.2f} s" for k in veach]
        if mitsuba:
            cells.append(f"**{r['ratio']:.2f}×** ({e / mine[0]:.2f} × {t / mine[1]:.2f})")
        else:
            cells.append("–")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def chart(rows, path=os.path.join(OUT, "efficiency.png")):
    """Each sampler's efficiency relative to Mitsuba's independent sampler, per scene and spp."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    labels = sorted({k for r in rows for k in r["results"]})
    figure, axis = plt.subplots(figsize=(11, 4))
    width = 0.8 / len(labels)
    for k, label in enumerate(labels):
        values = []
        for r in rows:
            base = r["results"].get("mitsuba independent") or r["results"]["veach independent"]
            e, s, _ = r["results"].get(label, (np.inf, 1, 0))
            values.append(base[0] * base[1] / (e * s))
        axis.bar(np.arange(len(rows)) + (k - len(labels) / 2) * width, values, width, label=label)
    axis.set_yscale("log")
    axis.set_xticks(np.arange(len(rows)), [f"{r['scene']}\n{r['spp']}" for r in rows], fontsize=8)
    axis.set_ylabel("efficiency ÷ Mitsuba independent")
    axis.legend(fontsize=7, ncol=3)
    figure.tight_layout()
    figure.savefig(path, dpi=100)


if __name__ == "__main__":
    main()
