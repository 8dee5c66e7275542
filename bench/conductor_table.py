#!/usr/bin/env python3
"""Prints the named conductors of Mitsuba 3 (`<string name="material" value="Au"/>`) as
linear-sRGB η and k, reduced from mitsuba-data's ior/*.spd as Mitsuba's RGB variants reduce
them (`spectrum_list_to_srgb(..., bounded=False, d65=False)`), for
src/scene/mitsuba/conductors.rs.

    python bench/conductor_table.py --data PATH_TO_MITSUBA_DATA > table.txt
"""
import argparse
import pathlib

import mitsuba as mi

mi.set_variant("scalar_rgb")


def read_spd(path):
    wavelengths, values = [], []
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        w, v = line.split()[:2]
        wavelengths.append(float(w))
        values.append(float(v))
    return wavelengths, values


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--data", required=True, type=pathlib.Path)
    folder = parser.parse_args().data / "ior"
    names = sorted({p.name.split(".")[0] for p in folder.glob("*.eta.spd")})
    for name in names:
        rgb = []
        for part in ("eta", "k"):
            w, v = read_spd(folder / f"{name}.{part}.spd")
            color = mi.spectrum_list_to_srgb(w, v, bounded=False, d65=False)
            rgb.append(", ".join(f"{float(color[i]):.6}" for i in range(3)))
        print(f'    ("{name}", [{rgb[0]}], [{rgb[1]}]),')


if __name__ == "__main__":
    main()
