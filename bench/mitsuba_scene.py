"""A veach scene file as a Mitsuba 3 scene dictionary (for mi.load_dict).

perspective sensor (fov_axis = "y", box filter, independent sampler), the `direct` integrator
with one emitter and one BSDF sample (veach's `mis` 1 + 1), two-sided diffuse or GGX
roughconductor without Fresnel (material = "none"), area, sphere, point and constant emitters.
Each OBJ is split by `usemtl` into one mesh per material, written beside the output. Ward
materials and environment maps have no Mitsuba equivalent here: such scenes are refused.
"""

import os
import tomllib


class Unsupported(Exception):
    pass


def rgb(value):
    return {"type": "rgb", "value": [float(c) for c in value]}


def read_mtl(path):
    materials, current = {}, None
    if not os.path.isfile(path):
        return materials
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            words = line.split()
            if not words or words[0].startswith("#"):
                continue
            if words[0] == "newmtl":
                current = materials.setdefault(" ".join(words[1:]), {})
            elif current is not None and words[0] in ("Kd", "Ks", "Ke", "Ns", "Pr"):
                current[words[0]] = [float(w) for w in words[1:4]]
    return materials


def split_obj(path, out_dir):
    """The OBJ's faces grouped by material, each group written as its own OBJ: [(file, mtl)]."""
    positions, groups, material, mtl_files = [], {}, None, []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                positions.append(words[1:4])
            elif words[0] == "usemtl":
                material = " ".join(words[1:])
            elif words[0] == "mtllib":
                mtl_files.append(os.path.join(os.path.dirname(path), " ".join(words[1:])))
            elif words[0] == "f":
                corners = [int(c.split("/")[0]) for c in words[1:]]
                corners = [c - 1 if c > 0 else len(positions) + c for c in corners]
                faces = groups.setdefault(material, [])
                for i in range(1, len(corners) - 1):
                    faces.append((corners[0], corners[i], corners[i + 1]))
    mtl = {}
    for file in mtl_files:
        mtl.update(read_mtl(file))
    stem = os.path.splitext(os.path.basename(path))[0]
    parts = []
    for index, (name, faces) in enumerate(groups.items()):
        used = sorted({v for face in faces for v in face})
        remap = {v: i + 1 for i, v in enumerate(used)}
        out = os.path.join(out_dir, f"{stem}-{index}.obj")
        with open(out, "w") as f:
            f.writelines(f"v {' '.join(positions[v])}\n" for v in used)
            f.writelines(f"f {remap[a]} {remap[b]} {remap[c]}\n" for a, b, c in faces)
        parts.append((out, mtl.get(name, {})))
    return parts


def bsdf(material):
    kind = material["type"]
    if kind == "diffuse":
        inner = {"type": "diffuse", "reflectance": rgb(material["albedo"])}
    elif kind == "ggx":
        inner = {
            "type": "roughconductor",
            "material": "none",
            "distribution": "ggx",
            "alpha": float(material["alpha"]),
            "sample_visible": True,
            "specular_reflectance": rgb(material["reflectance"]),
        }
    else:
        raise Unsupported(f"Mitsuba 3 has no {kind} BSDF")
    return {"type": "twosided", "material": inner}


def mtl_bsdf(mtl):
    if "Pr" in mtl or "Ns" in mtl and "Ks" in mtl:
        raise Unsupported("MTL Ward or GGX materials are not converted")
    return bsdf({"type": "diffuse", "albedo": mtl.get("Kd", [0.5, 0.5, 0.5])})


def convert(scene_path, spp, out_dir):
    """The scene dictionary, and the film size."""
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    folder = os.path.dirname(os.path.abspath(scene_path))
    camera, film = scene["camera"], scene["film"]
    import mitsuba as mi

    result = {
        "type": "scene",
        "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 1},
        "sensor": {
            "type": "perspective",
            "fov": float(camera["fov"]),
            "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(
                origin=camera["eye"], target=camera["target"], up=camera.get("up", [0.0, 1.0, 0.0])
            ),
            "sampler": {"type": "independent", "sample_count": spp},
            "film": {
                "type": "hdrfilm",
                "width": film["width"],
                "height": film["height"],
                "rfilter": {"type": "box"},
                "pixel_format": "rgb",
            },
        },
    }
    if "environment" in scene:
        environment = scene["environment"]
        if "radiance" not in environment:
            raise Unsupported("environment maps are not converted")
        scale = environment.get("scale", 1.0)
        result["environment"] = {"type": "constant", "radiance": rgb([scale * c for c in environment["radiance"]])}
    materials = {m["name"]: m for m in scene.get("material", [])}
    for index, mesh in enumerate(scene.get("mesh", [])):
        obj = os.path.join(folder, mesh["file"])
        # A mesh with its own material needs no split by MTL material: Mitsuba reads it as it is.
        parts = [(obj, {})] if "material" in mesh or "emission" in mesh else split_obj(obj, out_dir)
        for part, (file, mtl) in enumerate(parts):
            shape = {"type": "obj", "filename": file, "face_normals": True}
            emission = mesh.get("emission") or (mtl.get("Ke") if max(mtl.get("Ke", [0])) > 0 else None)
            if emission:
                shape["emitter"] = {"type": "area", "radiance": rgb(emission)}
                shape["bsdf"] = {"type": "diffuse", "reflectance": rgb([0, 0, 0])}
            elif "material" in mesh:
                shape["bsdf"] = bsdf(materials[mesh["material"]])
            else:
                shape["bsdf"] = mtl_bsdf(mtl)
            result[f"mesh{index}_{part}"] = shape
    for index, light in enumerate(scene.get("light", [])):
        if light["type"] == "sphere":
            result[f"light{index}"] = {
                "type": "sphere",
                "center": light["center"],
                "radius": float(light["radius"]),
                "emitter": {"type": "area", "radiance": rgb(light["radiance"])},
            }
        else:
            result[f"light{index}"] = {
                "type": "point",
                "position": light["position"],
                "intensity": rgb(light["intensity"]),
            }
    return result, (film["width"], film["height"])
