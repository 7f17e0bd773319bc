#!/usr/bin/env python3
"""Generates the glTF demo scenes in content/scenes (Python 3 standard library only).

    python3 tools/content/make_scenes.py            # writes every scene
    python3 tools/content/make_scenes.py lights     # writes content/scenes/lights.gltf

The functions below are a small library for building scenes: geometry (plane, uv_sphere,
cube), a GltfBuilder that adds meshes, materials, nodes, lights and cameras, and `write`,
which stores the .gltf with its buffer in a .bin beside it. Later scenes reuse them.
"""
import json
import math
import re
import struct
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "content" / "scenes"


# [SECTION] Geometry: dicts of flat lists (positions, normals, uvs) and triangle indices.
# UVs follow glTF: origin at the top left of the image, v grows downwards.
def plane(size, subdivisions):
    """A size x size floor in the XZ plane facing +Y, made of subdivisions^2 quads."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    n = subdivisions
    for row in range(n + 1):
        for col in range(n + 1):
            u, v = col / n, row / n
            geometry["positions"] += [(u - 0.5) * size, 0.0, (v - 0.5) * size]
            geometry["normals"] += [0.0, 1.0, 0.0]
            geometry["uvs"] += [u, v]
    for row in range(n):
        for col in range(n):
            a = row * (n + 1) + col
            b, c, d = a + 1, a + n + 1, a + n + 2
            geometry["indices"] += [a, c, b, b, c, d]
    return geometry


def uv_sphere(radius, segments, rings):
    """A sphere around the origin: `segments` around the Y axis, `rings` from pole to pole."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    for ring in range(rings + 1):
        theta = math.pi * ring / rings
        for seg in range(segments + 1):
            phi = 2.0 * math.pi * seg / segments
            n = [math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)]
            geometry["positions"] += [radius * c for c in n]
            geometry["normals"] += n
            geometry["uvs"] += [seg / segments, ring / rings]
    for ring in range(rings):
        for seg in range(segments):
            a = ring * (segments + 1) + seg
            b, c, d = a + 1, a + segments + 1, a + segments + 2
            if ring != 0:
                geometry["indices"] += [a, c, b]
            if ring != rings - 1:
                geometry["indices"] += [b, c, d]
    return geometry


def cube(size):
    """An axis-aligned cube around the origin with flat faces (4 vertices each)."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    h = size / 2.0
    # (normal, right, up): the face's corners are normal*h +- right*h +- up*h.
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for normal, right, up in faces:
        base = len(geometry["positions"]) // 3
        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
            sx, sy = du * 2 - 1, 1 - dv * 2
            geometry["positions"] += [h * (normal[i] + sx * right[i] + sy * up[i])
                                      for i in range(3)]
            geometry["normals"] += list(normal)
            geometry["uvs"] += [du, dv]
        geometry["indices"] += [base, base + 2, base + 1, base, base + 3, base + 2]
    return geometry


# [SECTION] Rotations: glTF quaternions [x, y, z, w].
def quat_axis_angle(axis, angle):
    s = math.sin(angle / 2.0)
    length = math.sqrt(sum(c * c for c in axis))
    return [axis[0] / length * s, axis[1] / length * s, axis[2] / length * s, math.cos(angle / 2.0)]


def quat_multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz]


def quat_yaw_pitch(yaw, pitch):
    """Turn by `yaw` about +Y, then tilt by `pitch` about the turned +X (negative looks down)."""
    return quat_multiply(quat_axis_angle((0, 1, 0), yaw), quat_axis_angle((1, 0, 0), pitch))


def look_down_from(position, target):
    """The rotation that points a node's -Z axis (its view or light direction) at `target`."""
    d = [target[i] - position[i] for i in range(3)]
    yaw = math.atan2(-d[0], -d[2])
    pitch = math.atan2(d[1], math.hypot(d[0], d[2]))
    return quat_yaw_pitch(yaw, pitch)


# [SECTION] The builder
class GltfBuilder:
    def __init__(self, generator="tools/content/make_scenes.py"):
        self.doc = {"asset": {"version": "2.0", "generator": generator}, "scene": 0,
                    "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                    "accessors": [], "bufferViews": [], "buffers": []}
        self.bin = bytearray()

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin),
                                        "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.doc["bufferViews"]) - 1

    def _floats(self, values, width, with_bounds=False):
        view = self._view(struct.pack("<%df" % len(values), *values), 34962)
        accessor = {"bufferView": view, "componentType": 5126, "count": len(values) // width,
                    "type": {2: "VEC2", 3: "VEC3", 4: "VEC4"}[width]}
        if with_bounds:
            columns = [values[i::width] for i in range(width)]
            accessor["min"] = [min(c) for c in columns]
            accessor["max"] = [max(c) for c in columns]
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def _indices(self, indices):
        wide = max(indices) > 65535
        data = struct.pack("<%d%s" % (len(indices), "I" if wide else "H"), *indices)
        view = self._view(data, 34963)
        self.doc["accessors"].append({"bufferView": view, "count": len(indices), "type": "SCALAR",
                                      "componentType": 5125 if wide else 5123})
        return len(self.doc["accessors"]) - 1

    def add_material(self, name, base_color, roughness=0.5, extras=None):
        material = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(base_color), "metallicFactor": 0.0,
            "roughnessFactor": roughness}}
        if extras:
            material["extras"] = extras
        self.doc["materials"].append(material)
        return len(self.doc["materials"]) - 1

    def add_mesh(self, name, geometry, material):
        attributes = {"POSITION": self._floats(geometry["positions"], 3, True),
                      "NORMAL": self._floats(geometry["normals"], 3),
                      "TEXCOORD_0": self._floats(geometry["uvs"], 2)}
        primitive = {"attributes": attributes, "indices": self._indices(geometry["indices"]),
                     "material": material}
        self.doc["meshes"].append({"name": name, "primitives": [primitive]})
        return len(self.doc["meshes"]) - 1

    def add_node(self, name, translation=None, rotation=None, scale=None, parent=None,
                 extras=None, **refs):
        """Adds a node (mesh=, camera=, light= take indices) under `parent` or the scene."""
        node = {"name": name}
        for key, value in (("translation", translation), ("rotation", rotation),
                           ("scale", scale), ("extras", extras)):
            if value is not None:
                node[key] = value
        for key in ("mesh", "camera"):
            if key in refs:
                node[key] = refs[key]
        if "light" in refs:
            node["extensions"] = {"KHR_lights_punctual": {"light": refs["light"]}}
        self.doc["nodes"].append(node)
        index = len(self.doc["nodes"]) - 1
        if parent is None:
            self.doc["scenes"][0]["nodes"].append(index)
        else:
            self.doc["nodes"][parent].setdefault("children", []).append(index)
        return index

    def add_light(self, name, kind, color, intensity, range=None, cone=None, extras=None):
        """kind: "point", "spot" or "directional"; cone: (inner, outer) radians for spots."""
        lights = self.doc.setdefault("extensions", {}).setdefault(
            "KHR_lights_punctual", {"lights": []})["lights"]
        light = {"name": name, "type": kind, "color": list(color), "intensity": intensity}
        if range is not None:
            light["range"] = range
        if cone is not None:
            light["spot"] = {"innerConeAngle": cone[0], "outerConeAngle": cone[1]}
        if extras:
            light["extras"] = extras
        lights.append(light)
        used = self.doc.setdefault("extensionsUsed", [])
        if "KHR_lights_punctual" not in used:
            used.append("KHR_lights_punctual")
        return len(lights) - 1

    def add_camera(self, name, yfov=0.8, znear=0.1, zfar=None):
        perspective = {"yfov": yfov, "znear": znear}
        if zfar is not None:
            perspective["zfar"] = zfar
        self.doc.setdefault("cameras", []).append(
            {"name": name, "type": "perspective", "perspective": perspective})
        return len(self.doc["cameras"]) - 1

    def set_ambient(self, rgb):
        self.doc["scenes"][0].setdefault("extras", {})["ambient"] = list(rgb)

    def write(self, path):
        """Writes `path` (.gltf) and its buffer as the .bin beside it."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        bin_path = path.with_suffix(".bin")
        bin_path.write_bytes(bytes(self.bin))
        self.doc["buffers"] = [{"uri": bin_path.name, "byteLength": len(self.bin)}]
        path.write_text(to_json(self.doc) + "\n")
        return path


def to_json(doc):
    """Indented JSON with lists of numbers kept on one line."""
    text = json.dumps(doc, indent=1)
    number_list = re.compile(r"\[\s*(-?[\d.e+-]+(?:,\s*-?[\d.e+-]+)*)\s*\]")
    return number_list.sub(lambda m: "[" + re.sub(r"\s+", "", m.group(1)).replace(",", ", ") + "]",
                           text)


# [SECTION] Scenes
def lights_scene():
    """One light of each type over a floor, with a sphere and a cube, default materials."""
    b = GltfBuilder()
    floor = b.add_material("Floor", (0.8, 0.8, 0.8, 1.0), roughness=0.8)
    red = b.add_material("Sphere", (0.8, 0.25, 0.2, 1.0), roughness=0.3)
    blue = b.add_material("Cube", (0.2, 0.35, 0.8, 1.0), roughness=0.5)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(12.0, 16), floor))
    b.add_node("Sphere", translation=[-1.5, 1.0, 0.5],
               mesh=b.add_mesh("Sphere", uv_sphere(1.0, 32, 16), red))
    b.add_node("Cube", translation=[1.5, 0.5, 0.5], rotation=quat_axis_angle((0, 1, 0), 0.4),
               mesh=b.add_mesh("Cube", cube(1.0), blue))

    point = b.add_light("Point", "point", (1.0, 0.9, 0.75), 30.0, range=8.0)
    b.add_node("Point Light", translation=[-3.0, 2.5, -1.0], light=point)
    spot = b.add_light("Spot", "spot", (0.6, 0.75, 1.0), 60.0, range=12.0, cone=(0.35, 0.5))
    b.add_node("Spot Light", translation=[0.0, 4.0, -1.0],
               rotation=quat_axis_angle((1, 0, 0), -math.pi / 2), light=spot)
    sun = b.add_light("Directional", "directional", (1.0, 0.95, 0.85), 0.4)
    b.add_node("Directional Light", translation=[3.0, 4.0, -1.0],
               rotation=quat_yaw_pitch(math.radians(30), math.radians(-50)), light=sun)

    eye = [0.0, 7.0, 10.0]
    b.add_node("Main", translation=eye, rotation=look_down_from(eye, [0.0, 0.5, 0.0]),
               camera=b.add_camera("Main", yfov=0.8, znear=0.1, zfar=100.0))
    b.set_ambient((0.03, 0.03, 0.03))
    return b


SCENE_BUILDERS = {"lights": lights_scene}


def main(names):
    for name in names or SCENE_BUILDERS:
        path = SCENE_BUILDERS[name]().write(SCENES / (name + ".gltf"))
        print("wrote", path.relative_to(ROOT))


if __name__ == "__main__":
    main(sys.argv[1:])
