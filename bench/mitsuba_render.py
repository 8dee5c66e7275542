"""Renders a veach scene file with Mitsuba 3: python mitsuba_render.py SCENE SPP OUT.exr VARIANT."""

import os
import sys
import time

import mitsuba as mi

scene_path, spp, output, variant = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
mi.set_variant(variant)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mitsuba_scene import convert  # noqa: E402

start = time.time()
description, _ = convert(scene_path, spp, os.path.dirname(os.path.abspath(output)))
converted = time.time()
scene = mi.load_dict(description)
loaded = time.time()
image = mi.render(scene, spp=spp)
mi.util.write_bitmap(output, image)
# The runner leaves the conversion out of Mitsuba's time: a user would convert once.
print(f"convert {converted - start:.3f} s, load {loaded - converted:.3f} s, render {time.time() - loaded:.3f} s")
