"""Real Mitsuba 3 scenes, unedited, rendered by veach (`veach render SCENE.xml`, with
`--direct-only` where the scene path-traces deeper) and by Mitsuba 3.9.1 (llvm_ad_rgb) with its
`direct` integrator (1 emitter + 1 BSDF sample) on the same file, at equal spp. A scene agrees
when the image means are within 3 % and every 8 x 8 block's mean within 5 standard errors
(from two seeds of each renderer). Not part of `cargo test`; see the README's "Mitsuba 3 scenes".

    python bench/real_scenes.py --data PATH_TO_MITSUBA_DATA [--tutorials PATH_TO_TUTORIALS]
                                [--plt PATH_TO_MITSUBA3_PLT] [--veach target/release/veach]
                                [--spp N] [--only TEXT]

PATH_TO_MITSUBA_DATA is a checkout of https://github.com/mitsuba-renderer/mitsuba-data,
PATH_TO_TUTORIALS one of https://github.com/mitsuba-renderer/mitsuba-tutorials and
PATH_TO_MITSUBA3_PLT one of https://github.com/ZenithGD/mitsuba3-plt, a user's research
repository (the scenes of each are skipped without it).
"""

import argparse
import os
import subprocess
import sys

from run import OUT, ROOT, agreement, read_exr

# Files in mitsuba-data; each is rendered with --direct-only (a no-op where the scene's own
# integrator is already `direct`), as Mitsuba renders it with `direct`.
SCENES = [
    "docs/scenes/bsdf_bumpmap_without.xml",
    "docs/scenes/bsdf_conductor_aluminium.xml",
    "docs/scenes/bsdf_conductor_gold.xml",
    "docs/scenes/bsdf_dielectric_diamond.xml",
    "docs/scenes/bsdf_dielectric_glass.xml",
    "docs/scenes/bsdf_diffuse_plain.xml",
    "docs/scenes/bsdf_diffuse_textured.xml",
    "docs/scenes/bsdf_mask_before.xml",
    "docs/scenes/bsdf_normalmap_without.xml",
    "docs/scenes/bsdf_plastic_default.xml",
    "docs/scenes/bsdf_plastic_diffuse.xml",
    "docs/scenes/bsdf_plastic_nopreserve.xml",
    "docs/scenes/bsdf_plastic_preserve.xml",
    "docs/scenes/bsdf_plastic_shiny.xml",
    "docs/scenes/bsdf_roughconductor_copper.xml",
    "docs/scenes/bsdf_roughdielectric_glass.xml",
    "docs/scenes/bsdf_roughdielectric_rough.xml",
    "docs/scenes/bsdf_roughplastic_beckmann.xml",
    "docs/scenes/bsdf_roughplastic_diffuse.xml",
    "docs/scenes/bsdf_roughplastic_ggx.xml",
    "docs/scenes/bsdf_roughplastic_nopreserve.xml",
    "docs/scenes/bsdf_roughplastic_preserve.xml",
    "docs/scenes/bsdf_thindielectric_glass.xml",
    "docs/scenes/bsdf_twosided_cbox.xml",
    "docs/scenes/bsdf_twosided_cbox_onesided.xml",
    "docs/scenes/emitter_spot_no_texture.xml",
    "docs/scenes/integrator_aov.xml",
    "docs/scenes/integrator_depth_2.xml",
    "docs/scenes/integrator_depth_3.xml",
    "docs/scenes/integrator_depth_inf.xml",
    "docs/scenes/integrator_direct_both.xml",
    "docs/scenes/integrator_direct_bsdf.xml",
    "docs/scenes/integrator_direct_lum.xml",
    "docs/scenes/shape_disk.xml",
    "docs/scenes/shape_disk_parameterization.xml",
    "docs/scenes/shape_ply_bunny.xml",
    "docs/scenes/shape_ply_bunny_facet.xml",
    "docs/scenes/shape_rectangle.xml",
    "docs/scenes/shape_rectangle_parameterization.xml",
    "docs/scenes/shape_sphere_light_analytic.xml",
    "docs/scenes/shape_sphere_light_mesh.xml",
    "docs/scenes/texture_checkerboard.xml",
    "docs/scenes/variants_cbox_rgb.xml",
    "docs/scenes/variants_cbox_spectral.xml",
    "scenes/cbox/cbox-rgb.xml",
    "scenes/cbox/cbox-spectral.xml",
    "scenes/cbox/cbox.xml",
    "scenes/hello.xml",
    "scenes/matpreview/matpreview.xml",
    "tests/scenes/floating_sphere/test_directional_direct.xml",
    "docs/scenes/bsdf_mask_after.xml",
    "tests/scenes/bsdf_spheres/test_arealight_path.xml",
]

# Scenes whose own integrator hides the emitters: Mitsuba's `direct` is told so too.
HIDE_EMITTERS = {"scenes/lego/scene.xml"}

# Files in mitsuba-tutorials.
TUTORIAL_SCENES = [
    "scenes/cbox.xml",
    "scenes/simple.xml",
    "scenes/lego/scene.xml",
]

# Files in ZenithGD/mitsuba3-plt that use only Mitsuba's own plugins.
PLT_SCENES = [
    "scenes/veach-mis/scene.xml",
]

MITSUBA = """
import sys, numpy as np, mitsuba as mi
mi.set_variant("llvm_ad_rgb")
try:
    scene = mi.load_file(sys.argv[1], spp=int(sys.argv[2]))
except Exception:
    scene = mi.load_file(sys.argv[1])
direct = mi.load_dict({"type": "direct", "hide_emitters": sys.argv[3] == "hide"})
for seed, out in enumerate(sys.argv[4:]):
    image = mi.render(scene, integrator=direct, spp=int(sys.argv[2]), seed=seed)
    mi.Bitmap(np.array(image)[..., :3]).write(out)
"""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--data", required=True, help="a checkout of mitsuba-renderer/mitsuba-data")
    parser.add_argument("--tutorials", help="a checkout of mitsuba-renderer/mitsuba-tutorials")
    parser.add_argument("--plt", help="a checkout of ZenithGD/mitsuba3-plt")
    parser.add_argument("--veach", default=os.path.join(ROOT, "target", "release", "veach"))
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--only", help="render only the scenes whose path contains this")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    env = dict(os.environ)
    if "DRJIT_LIBLLVM_PATH" not in env:
        sys.exit("set DRJIT_LIBLLVM_PATH to libLLVM.so.19.1 (dpkg -L libllvm19 shows where)")
    print(f"{'scene':<34}{'spp':>6}{'veach mean':>12}{'mitsuba mean':>14}{'mean diff':>11}{'max |z|':>9}  agree")
    scenes = [(args.data, "", s) for s in SCENES]
    if args.tutorials:
        scenes += [(args.tutorials, "tutorials-", s) for s in TUTORIAL_SCENES]
    if args.plt:
        scenes += [(args.plt, "plt-", s) for s in PLT_SCENES]
    for root, prefix, relative in [s for s in scenes if args.only is None or args.only in s[2]]:
        scene = os.path.join(root, relative)
        name = prefix + relative.replace("/", "-").removesuffix(".xml")
        out = lambda tag: os.path.join(OUT, f"real-{name}-{tag}.exr")  # noqa: E731
        flags = ["--direct-only", "-D", f"spp={args.spp}"]
        for seed, tag in ((0, "veach"), (1, "veach-seed1")):
            subprocess.run([args.veach, "render", scene, "--spp", str(args.spp), "--seed", str(seed),
                            "--sampler", "independent", "-o", out(tag), *flags], check=True, capture_output=True)
        hide = "hide" if relative in HIDE_EMITTERS else "show"
        subprocess.run([sys.executable, "-c", MITSUBA, scene, str(args.spp), hide, out("mitsuba"), out("mitsuba-seed1")],
                       check=True, env=env, capture_output=True, cwd=os.path.dirname(scene))
        images = [read_exr(out(tag)) for tag in ("veach", "veach-seed1", "mitsuba", "mitsuba-seed1")]
        z, mean_difference = agreement(*images)
        agree = "yes" if z < 5 and mean_difference < 0.03 else "no"
        print(f"{prefix + relative:<34}{args.spp:>6}{images[0].mean():>12.5f}{images[2].mean():>14.5f}"
              f"{100 * mean_difference:>10.2f}%{z:>9.1f}  {agree}", flush=True)


if __name__ == "__main__":
    main()
