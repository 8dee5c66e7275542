"""Where a veach render's CPU time goes, stage by stage, in ns per pixel sample.

    python bench/stages.py [--veach target/release/veach] SCENE PIXEL_SAMPLES -- RENDER_ARGS...

Runs `veach render SCENE RENDER_ARGS` under `perf record -e cpu-clock`, maps every sample's
address through its chain of inlined functions (`addr2line -i`; the release build keeps debug
information) and charges it to the first stage it finds from the innermost frame out. Samples
inside libembree are Embree's. PIXEL_SAMPLES is width x height x spp of the render.
"""

import argparse
import collections
import os
import re
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
FREQUENCY = 2000

# (stage, inlined function names that mark it); the first match from the innermost frame wins.
STAGES = [
    ("ray queries: packets, masks, spheres in vector lanes",
     ["trace_packet", "occlude_packet", "intersect_in", "intersect_run", "occluded_batch",
      "intersect_emitters_batch", "veach_intersect", "veach_occluded"]),
    ("BSDF rays: emissive triangles tested outside Embree",
     ["intersect_lanes", "RaySpace::new", "sheared", "permuted", "HitLanes::hit"]),
    ("light samples: selection", ["select"]),
    ("light samples: emitter sampling", ["sample_area", "sample_solid_angle", "faces"]),
    ("light samples: BSDF eval, pdf, shadow ray", ["draw_light"]),
    ("BSDF samples: sampling", ["draw_bsdf", "draw_diffuse", "gather_diffuse", "push_diffuse", "compute_lanes"]),
    ("BSDF samples: emitter found, light pdf", ["bsdf_target", "finish_bsdf", "aim_bsdf_rays"]),
    ("camera hit -> shading point", ["first_hit", "add_surface", "group_by_kind", "shade_triangle_hits", "reconstruct", "reconstruct_lanes", "plain_mesh", "TriangleHits::push"]),
    ("camera rays", ["rays", "trace_camera_rays"]),
    ("draws (sampler values)", ["next_technique_values", "next_f32s", "next_vec2s"]),
    ("MIS weights and sums", ["weighted_light", "weighted_bsdf", "one_sample_weighted"]),
    ("wave: fill", ["fill"]),
    ("wave: add to film", ["add_to"]),
    ("wave: stage loops", ["sample_stage", "radiance_wave", "pilot_wave", "mis_stages", "add_results"]),
]


def marks(frame, key):
    """Whether `frame` (a demangled or mangled function name) is the function `key`; a key with
    a type (`ShadingPoints::push`) matches that type's method alone."""
    mangled = "".join(f"{len(part)}{part}" for part in key.split("::"))
    return frame == key or frame.startswith(key + "<") or f"{mangled}17h" in frame or \
        frame.endswith("::" + key)


def stage_of(chain):
    for frame in chain:
        for label, keys in STAGES:
            if any(marks(frame, key) for key in keys):
                return label
    return "other veach code"


def samples(binary, data):
    """Counts of perf samples by address in `binary`, and by stage outside it."""
    script = subprocess.run(["perf", "script", "-i", data, "-F", "ip,sym,symoff,dso", "--no-demangle"],
                            capture_output=True, text=True, check=True).stdout
    symbols = {}
    for line in subprocess.run(["nm", binary], capture_output=True, text=True, check=True).stdout.splitlines():
        fields = line.split()
        if len(fields) == 3:
            symbols[fields[2]] = int(fields[0], 16)
    by_address, by_stage = collections.Counter(), collections.Counter()
    name = os.path.basename(binary)
    for line in script.splitlines():
        fields = line.split()
        if len(fields) < 2:
            continue
        if "libembree" in fields[-1]:
            by_stage["Embree (inside the library)"] += 1
            continue
        found = re.search(r"\s(\S+)\+0x([0-9a-f]+)\s+\(", line)
        if name in fields[-1] and found and found.group(1) in symbols:
            by_address[symbols[found.group(1)] + int(found.group(2), 16)] += 1
        else:
            by_stage["other (libc, kernel)"] += 1
    return by_address, by_stage


def inline_chains(binary, addresses):
    """Each address's inlined functions, innermost first."""
    printed = subprocess.run(["addr2line", "-i", "-f", "-a", "-e", binary],
                             input="\n".join(hex(a) for a in addresses),
                             capture_output=True, text=True, check=True).stdout.splitlines()
    chains, current, index = {}, None, 0
    while index < len(printed):
        if printed[index].startswith("0x"):
            current = int(printed[index], 16)
            chains[current] = []
            index += 1
            continue
        chains[current].append(printed[index])
        index += 2
    # addr2line names the outermost function first, then the inlined frames from the innermost.
    return {a: (chain[1:] if len(chain) > 1 else chain) for a, chain in chains.items()}


def cpu():
    """The CPU model and its widest vector extensions, as the figures must carry them."""
    with open("/proc/cpuinfo") as info:
        text = info.read()
    model = re.search(r"model name\s*:\s*(.*)", text)
    flags = set(re.search(r"flags\s*:\s*(.*)", text).group(1).split())
    extensions = [f for f in ("avx2", "fma", "avx512f") if f in flags]
    return f"{model.group(1) if model else 'unknown CPU'}, {os.cpu_count()} threads, {' '.join(extensions)}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("scene")
    parser.add_argument("pixel_samples", type=float)
    parser.add_argument("render_args", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        data = os.path.join(scratch, "perf.data")
        render = [args.veach, "render", args.scene, "-o", os.path.join(scratch, "out.exr"),
                  *[a for a in args.render_args if a != "--"]]
        subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", str(FREQUENCY), "-o", data, *render],
                       check=True, stderr=subprocess.DEVNULL)
        by_address, by_stage = samples(args.veach, data)
    chains = inline_chains(args.veach, sorted(by_address))
    for address, count in by_address.items():
        by_stage[stage_of(chains.get(address, []))] += count
    print(f"machine: {cpu()}")
    total = sum(by_stage.values())
    per_sample = lambda n: n / FREQUENCY / args.pixel_samples * 1e9  # noqa: E731
    for label, count in by_stage.most_common():
        print(f"{label:45s} {100 * count / total:5.1f} %  {per_sample(count):7.1f} ns/pixel sample")
    print(f"{'all':45s} 100.0 %  {per_sample(total):7.1f} ns/pixel sample")


if __name__ == "__main__":
    main()
