"""The Mitsuba 3 scenes of tests/mitsuba/, rendered by Mitsuba 3.9.1 (llvm_ad_rgb) from the XML
and by veach from the same XML (`veach render SCENE.xml`), at equal spp: the image means must
agree within 1 % and every 8 x 8 block's mean within 5 standard errors (estimated from two seeds
of each renderer, whose noise differs: Mitsuba picks emitters uniformly, veach by power). Not
part of `cargo test`; see the README's "Mitsuba 3 scenes".

    python bench/mitsuba_import.py [--veach target/release/veach] [--spp N]
"""

import argparse
import glob
import os
import subprocess
import sys

import numpy as np

from run import OUT, ROOT, agreement, agrees, read_exr

MITSUBA = """
import sys, numpy as np, mitsuba as mi
mi.set_variant("llvm_ad_rgb")
scene = mi.load_file(sys.argv[1], spp=int(sys.argv[2]))
for seed, out in enumerate(sys.argv[3:]):
    mi.Bitmap(np.array(mi.render(scene, spp=int(sys.argv[2]), seed=seed))[..., :3]).write(out)
"""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--spp", type=int, default=1024)
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
    print(f"{'scene':<22}{'spp':>6}{'veach mean':>12}{'mitsuba mean':>14}{'mean diff':>11}{'max |z|':>9}  agree")
    for scene in sorted(glob.glob(os.path.join(ROOT, "tests", "mitsuba", "*.xml"))):
        name = os.path.splitext(os.path.basename(scene))[0]
        out = lambda tag: os.path.join(OUT, f"xml-{name}-{tag}.exr")  # noqa: E731
        for seed, tag in ((0, "veach"), (1, "veach-seed1")):
            subprocess.run([args.veach, "render", scene, "-D", f"spp={args.spp}", "--seed", str(seed),
                            "--sampler", "independent", "-o", out(tag)], check=True, capture_output=True)
        subprocess.run([sys.executable, "-c", MITSUBA, scene, str(args.spp), out("mitsuba"), out("mitsuba-seed1")],
                       check=True, env=env, capture_output=True)
        images = [read_exr(out(tag)) for tag in ("veach", "veach-seed1", "mitsuba", "mitsuba-seed1")]
        veach, mitsuba = images[0], images[2]
        z, mean_difference = agreement(*images)
        print(f"{name:<22}{args.spp:>6}{veach.mean():>12.5f}{mitsuba.mean():>14.5f}{100 * mean_difference:>10.2f}%"
              f"{z:>9.1f}  {agrees(z, mean_difference)}", flush=True)


if __name__ == "__main__":
    main()
