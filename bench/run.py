"""veach against Mitsuba 3 at equal samples, side by side in one run, and a cross-check that
the two images agree. Not part of `cargo test`; see the README's "Against Mitsuba 3".

    python bench/run.py [--veach target/release/veach] [--threads N] [--scale F] [--skip-scalar] [--skip-split]
                        [--repeats N]

Each row renders one scene with veach's packet path, veach's scalar path (`--packets false`),
Mitsuba's llvm_ad_rgb and Mitsuba's scalar_rgb (`direct` integrator, 1 emitter + 1 BSDF sample,
against veach's `mis` 1 + 1 with the power heuristic, both with independent samples), timing each whole process, and for
veach's packet path and Mitsuba llvm also the render alone (veach's `--stats` seconds; Mitsuba's
`mi.render`, with its JIT compilation), which leaves scene loading out. With --repeats N those two
run N times in turn and their medians are printed, so that a noisy machine's drift falls on both. After the table it
prints `embree_split.py`'s split of each row for both renderers: rays of each kind per pixel
sample, lanes per Embree call, Embree's time per ray of each kind, and CPU inside and outside
Embree per pixel sample (skipped with --skip-split, or where ../shared/tools/embree-shim is absent).
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

import embree_split

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "out")

TERRAIN_SCENE = """[camera]
eye = [0.0, 1.2, 2.2]
target = [0.0, 0.0, 0.0]
fov = 45.0

[film]
width = 384
height = 256

[[material]]
name = "metal"
type = "ggx"
reflectance = [0.8, 0.7, 0.6]
alpha = 0.25

[[mesh]]
file = "{mesh}"
material = "metal"

[[mesh]]
file = "quad-light.obj"
emission = [6.0, 6.0, 6.0]

[[light]]
type = "sphere"
center = [0.6, 0.8, -0.4]
radius = 0.1
radiance = [40.0, 30.0, 20.0]
"""
QUAD_LIGHT = "v -0.5 1.5 -0.5\nv 0.5 1.5 -0.5\nv 0.5 1.5 0.5\nv -0.5 1.5 0.5\nf 1 2 3\nf 1 3 4\n"


def terrain_scene(veach, triangles):
    name = f"terrain-{triangles // 1_000_000}m"
    mesh = os.path.join(OUT, f"{name}.obj")
    if not os.path.exists(mesh):
        subprocess.run([veach, "gen-mesh", "terrain", "--triangles", str(triangles), "-o", mesh], check=True)
    with open(os.path.join(OUT, "quad-light.obj"), "w") as f:
        f.write(QUAD_LIGHT)
    path = os.path.join(OUT, f"{name}.toml")
    with open(path, "w") as f:
        f.write(TERRAIN_SCENE.format(mesh=os.path.basename(mesh)))
    return name, path


def timed(command, env=None):
    """Whole-process seconds, less the scene conversion a Mitsuba run reports."""
    return timed_with_render(command, env)[0]


def timed_with_render(command, env=None):
    """Whole-process seconds (less Mitsuba's scene conversion) and the render's own seconds,
    from what a Mitsuba run prints or from the `--stats` file a veach command writes."""
    start = time.time()
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    seconds = time.time() - start
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{result.stderr}")
    words = result.stdout.split()
    printed = dict(zip(words, words[1:]))
    seconds -= float(printed.get("convert", 0.0))
    if "render" in printed:
        return seconds, float(printed["render"])
    if "--stats" not in command:
        return seconds, None
    stats = command[command.index("--stats") + 1]
    with open(stats) as f:
        return seconds, json.load(f)["seconds"]


def paired_medians(first, second, repeats):
    """The two renders alternated `repeats` times (first, second, first, ...), so that a noisy
    machine's drift falls on both: the medians of each one's (whole-process, render) seconds."""
    runs = [(first(), second()) for _ in range(max(1, repeats))]
    median = lambda values: float(np.median(values))  # noqa: E731
    return (median([a[0] for a, _ in runs]), median([a[1] for a, _ in runs]),
            median([b[0] for _, b in runs]), median([b[1] for _, b in runs]))


def machine(stats_path):
    """The CPU model, its vector extensions and the kernel level veach ran, for every table."""
    with open("/proc/cpuinfo") as f:
        info = f.read()
    model = next((line.split(":", 1)[1].strip() for line in info.splitlines() if line.startswith("model name")),
                 "unknown")
    flags = set(next((line.split(":", 1)[1].split() for line in info.splitlines() if line.startswith("flags")), []))
    vectors = [name for name in ("avx2", "fma", "avx512f", "avx512bw", "avx512vl") if name in flags]
    with open(stats_path) as f:
        kernels = json.load(f).get("kernels", "unknown")
    return {"cpu": model, "vector_extensions": vectors, "veach_kernels": kernels, "cores": os.cpu_count()}


def read_exr(path):
    import mitsuba as mi

    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def block_means(image, blocks=8):
    h, w = image.shape[0] // blocks * blocks, image.shape[1] // blocks * blocks
    trimmed = image[:h, :w]
    return trimmed.reshape(blocks, h // blocks, blocks, w // blocks, 3).mean(axis=(1, 3))


def agreement(veach_image, veach_other_seed, mitsuba_image, mitsuba_other_seed=None, blocks=8):
    """Largest |block mean difference| between Mitsuba and veach in units of its standard
    error, estimated per block from the pixels of each renderer's difference with a second seed
    (two independent images of the same noise; without Mitsuba's second seed its noise is taken
    to be veach's), and the relative difference of the image means."""
    h = veach_image.shape[0] // blocks * blocks
    w = veach_image.shape[1] // blocks * blocks
    shape = (blocks, h // blocks, blocks, w // blocks, 3)
    pixels = (h // blocks) * (w // blocks)

    def pixel_variance(image, other_seed):
        # Var(image − other seed) = 2 Var(one image's pixel), averaged over each block.
        return (image - other_seed)[:h, :w].reshape(shape).var(axis=(1, 3)) / 2

    veach_variance = pixel_variance(veach_image, veach_other_seed)
    mitsuba_variance = veach_variance if mitsuba_other_seed is None else pixel_variance(mitsuba_image, mitsuba_other_seed)
    # Noise-free blocks (a constant sky seen directly) differ by Mitsuba's float32 colour
    # round-off, ~1e-6 relative: that much is allowed as an error floor.
    standard_error = (np.sqrt((veach_variance + mitsuba_variance) / pixels)
                      + 1e-5 * np.abs(block_means(veach_image)) + 1e-9)
    z = np.abs(block_means(mitsuba_image) - block_means(veach_image)) / standard_error
    mean_difference = abs(mitsuba_image.mean() - veach_image.mean()) / max(veach_image.mean(), 1e-12)
    return float(z.max()), float(mean_difference)


def agrees(z, mean_difference):
    """Block means within 5 σ of the noise and image means within 1 %."""
    return "yes" if z < 5 and mean_difference < 0.01 else "no"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--scale", type=float, default=1.0, help="multiplies every row's spp")
    parser.add_argument("--skip-scalar", action="store_true", help="leave out Mitsuba's scalar_rgb")
    parser.add_argument("--skip-10m", action="store_true", help="leave out the 10 M-triangle terrain")
    parser.add_argument("--skip-split", action="store_true", help="leave out the Embree shim's split")
    parser.add_argument("--repeats", type=int, default=1,
                        help="alternate veach's packet path and Mitsuba llvm this many times, medians")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    env["DRJIT_NUM_THREADS"] = str(args.threads)
    rows = [
        ("cornell-box", os.path.join(ROOT, "scenes/cornell-box/scene.toml"), 1024),
        ("point-light", os.path.join(ROOT, "scenes/point-light/scene.toml"), 1024),
        ("tiny-light", os.path.join(ROOT, "scenes/tiny-light/scene.toml"), 1024),
        ("big-light", os.path.join(ROOT, "scenes/big-light/scene.toml"), 1024),
    ]
    rows.append((*terrain_scene(args.veach, 1_000_000), 256))
    if not args.skip_10m:
        rows.append((*terrain_scene(args.veach, 10_000_000), 64))
    print(f"{'scene':<14}{'spp':>6}{'veach packet s':>16}{'veach scalar s':>16}{'mitsuba llvm s':>16}"
          f"{'mitsuba scalar s':>18}{'packet/llvm speed':>19}{'render s veach/llvm':>21}{'render speed':>14}"
          f"{'max |z|':>9}{'mean diff':>11}  agree")
    results = []
    for name, scene, spp in rows:
        spp = max(1, int(spp * args.scale))
        out = lambda tag: os.path.join(OUT, f"{name}-{tag}.exr")  # noqa: E731
        veach = [args.veach, "render", scene, "--spp", str(spp), "--method", "mis", "--heuristic", "power",
                 "--light-samples", "1", "--bsdf-samples", "1", "--threads", str(args.threads),
                 "--sampler", "independent"]
        stats = os.path.join(OUT, f"{name}-veach-stats.json")
        mitsuba = [sys.executable, os.path.join(HERE, "mitsuba_render.py"), scene, str(spp)]
        packet, packet_render, llvm, llvm_render = paired_medians(
            lambda: timed_with_render(veach + ["-o", out("veach"), "--stats", stats]),
            lambda: timed_with_render(mitsuba + [out("mitsuba-llvm"), "llvm_ad_rgb"], env),
            args.repeats)
        scalar = timed(veach + ["-o", out("veach-scalar"), "--packets", "false"])
        timed(veach + ["-o", out("veach-seed1"), "--seed", "1"])
        mscalar = None if args.skip_scalar else timed(mitsuba + [out("mitsuba-scalar"), "scalar_rgb"], env)
        z, mean_difference = agreement(read_exr(out("veach")), read_exr(out("veach-seed1")),
                                       read_exr(out("mitsuba-llvm")))
        if not results:
            described = machine(stats)
            print(f"machine: {described['cpu']}, {described['cores']} cores, "
                  f"{' '.join(described['vector_extensions'])}; veach kernels {described['veach_kernels']}",
                  flush=True)
        results.append((name, spp, packet, scalar, llvm, mscalar, z, mean_difference, packet_render, llvm_render))
        with open(os.path.join(OUT, "results.json"), "w") as f:
            json.dump({"machine": described, "rows": results}, f)
        ms = f"{mscalar:>18.2f}" if mscalar else f"{'-':>18}"
        print(f"{name:<14}{spp:>6}{packet:>16.2f}{scalar:>16.2f}{llvm:>16.2f}{ms}"
              f"{llvm / packet:>18.2f}x{packet_render:>11.2f} /{llvm_render:>6.2f}{llvm_render / packet_render:>13.2f}x"
              f"{z:>9.1f}{100 * mean_difference:>10.2f}%  {agrees(z, mean_difference)}",
              flush=True)
    chart(results)
    floors = {}
    for (name, scene, _), row in zip(rows, results):
        floor = embree_floor(args.veach, scene, os.path.join(OUT, f"{name}-veach-stats.json"), args.threads)
        floors[name] = floor
        llvm_render = row[9]
        print(f"{name}: the render traces {floor['render_mrays']:.2f} M rays/s, {floor['share']:.2f} of the "
              f"bench-rays --scene bound of {floor['bound_mrays']:.2f} (packets of 8, {args.threads} threads); "
              f"Embree alone needs {floor['packet8_seconds']:.2f} s for its rays in packets of 8, "
              f"{floor['fastest_seconds']:.2f} s in each kind's fastest form, against Mitsuba's render "
              f"{llvm_render:.2f} s", flush=True)
    splits = [] if args.skip_split else split_rows(args, rows, results)
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump({"machine": described, "rows": results, "embree_floor": floors, "split": splits}, f)


def split_rows(args, rows, results):
    """Each row's Embree shim split for both renderers, printed as one table."""
    shim = embree_split.build_shim(OUT)
    if shim is None:
        print("no Embree shim beside the project (../shared/tools/embree-shim): split left out")
        return []
    splits = []
    for (name, scene, _), row in zip(rows, results):
        spp = row[1]
        pixel_samples = embree_split.film_pixels(args.veach, scene, OUT) * spp
        for renderer, split in (("veach", embree_split.veach_split), ("Mitsuba", embree_split.mitsuba_split)):
            arguments = (args.veach, scene) if renderer == "veach" else (scene,)
            splits.append((name, spp, renderer, split(*arguments, spp, args.threads, shim, pixel_samples)))
    embree_split.print_table(splits)
    return splits


def embree_floor(veach, scene, stats_path, threads):
    """What Embree alone costs the render's own rays: the seconds for each kind's count at the
    rate `bench-rays --scene` reaches in packets of 8 (the form the render traces) and in the
    fastest form it measures for that kind, and the render's rays/s as a share of the first."""
    result = subprocess.run([veach, "bench-rays", scene, "--scene", "--threads", str(threads)],
                            capture_output=True, text=True, check=True)
    rates = {}
    for line in result.stdout.splitlines():
        words = line.split()
        if len(words) >= 6 and words[0] in ("primary", "shadow", "secondary") and words[-1] != "-":
            rates.setdefault(words[0], {})[words[1]] = float(words[-1])
    with open(stats_path) as f:
        stats = json.load(f)
    counts = {"primary": stats["rays"]["camera"], "shadow": stats["rays"]["shadow"],
              "secondary": stats["rays"]["bsdf"]}
    # A kind without a rate costs Embree nothing (a few emissive triangles are tested outside it).
    traced = {kind: count for kind, count in counts.items() if count > 0 and kind in rates}
    packet8 = sum(count / (rates[kind]["packet8"] * 1e6) for kind, count in traced.items())
    fastest = sum(count / (max(rates[kind].values()) * 1e6) for kind, count in traced.items())
    bound = sum(traced.values()) / packet8 / 1e6
    render = stats["rays_per_second"] / 1e6
    return {"render_mrays": render, "bound_mrays": bound, "share": render / bound,
            "packet8_seconds": packet8, "fastest_seconds": fastest, "mrays": rates}


def chart(results, path=os.path.join(OUT, "speed-against-mitsuba.png")):
    """Bars of each renderer's speed relative to Mitsuba llvm_ad_rgb (1 = as fast), per scene."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    labels = ["veach packet", "veach scalar", "Mitsuba llvm_ad_rgb", "Mitsuba scalar_rgb"]
    figure, axis = plt.subplots(figsize=(9, 3.6))
    width = 0.2
    for k, label in enumerate(labels):
        values = [0 if r[2 + k] is None else r[4] / r[2 + k] for r in results]
        axis.bar(np.arange(len(results)) + (k - 1.5) * width, values, width, label=label)
    axis.axhline(1.0, color="black", linewidth=0.8)
    axis.set_xticks(np.arange(len(results)), [f"{r[0]}\n{r[1]} spp" for r in results])
    axis.set_ylabel("speed relative to Mitsuba llvm")
    axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=100)


if __name__ == "__main__":
    main()
