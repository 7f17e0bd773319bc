#!/usr/bin/env python3
"""Generates the glTF scenes in content/scenes (Python 3 standard library only).

    python3 tools/content/make_scenes.py                  # writes every scene
    python3 tools/content/make_scenes.py lights shadows   # writes only the scenes named

The scenes are built from a small library: geometry.py (plane, uv_sphere, box, cube, torus,
cylinder; transformed, merged and tiled_box to shape, join and texture them; glTF rotations),
a GltfBuilder that adds meshes, materials, nodes, lights and cameras, and `write`,
which stores the .gltf with its buffer in a .bin beside it. Later scenes reuse them.

The scenes and what they are for:
- lights.gltf: one light of each type over a floor with a sphere and a cube, default
  materials; the smallest scene that exercises every light path.
- shadows.gltf: the thesis's shadow scene (fig. 8.10-8.11): a radius-0.7 sphere floating 0.5
  above a 12x12 floor, lit at once by a white point light "Point", a blue spot "Spot" and an
  orange directional "Sun", each throwing its own shadow of the sphere in another direction;
  camera "Main" (16:9) from above and in front shows all three.
- entrance.gltf: the thesis's entrance scene (fig. 8.7-8.9) and the demo scene: a parallax
  stone floor, the brushed steel facade "Steel Wall" with a doorway and two glass doors, a
  lobby behind, pillars, a silver sphere on a pedestal; a white point light by the door, an
  orange sun from the left, a blue spot on the right of the wall. Its materials are graph
  materials (stone-floor, brushed-steel, glass-door, silver).
- ship.gltf: a space ship (fig. 8.2-8.3) with materials/ship.mat, a sun and a point light.
- magnify.gltf: vertex magnification (fig. 8.6): a sphere, a torus and a cylinder with
  materials/magnify.mat behind the same three with materials/glossy-graph.mat (fig. 8.1).
- shadow-<setup>-<light>.gltf, setup in {resting, wall, sphere}, light in {directional, spot,
  point}: test scenes for `loom shadowcheck`, which renders each light alone and compares the
  GPU's shadow mask with Embree's pixel by pixel at 512x512. One shadow-casting light (2048
  map; "Sun", "Spot" or "Point"), one square camera "Main" aimed where shadow mapping fails:
  - resting: a unit cube and a radius-0.5 sphere resting exactly on a 10x10 floor, seen from
    low and close, light from the left (a little in front), shadows to the right: the contact
    lines on the shadowed side (peter-panning, leaks), the cube's front face lit at ~70 degrees
    from its normal, the sphere's terminator and the floor under a 45-degree light (acne).
  - wall: a thin wall (4 x 2 x 0.05) on the floor with a 0.3 cube against its base, lit from
    the front left at ~40-45 degrees elevation so the wall's face takes the light at about 60
    degrees from its normal (acne) and the wall's shadow leaves its base at the right end,
    where the camera (front right) sees the thin occluder's contact with the floor.
  - sphere: a radius-0.6 sphere floating 0.4 above a 10x10 floor, light from above left (a
    little in front), so its elliptic shadow lies on the floor right of the sphere's foot, apart
    from the sphere: any peter-panning shifts a shadow with no contact to hide it.
"""
import json
import math
import re
import struct
import sys
from pathlib import Path

from geometry import (box, cube, cylinder, look_down_from, merged, plane, quat_axis_angle,
                      quat_yaw_pitch, tiled_box, torus, transformed, uv_sphere)

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "content" / "scenes"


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

    def add_camera(self, name, yfov=0.8, znear=0.1, zfar=None, aspect_ratio=None):
        perspective = {"yfov": yfov, "znear": znear}
        if zfar is not None:
            perspective["zfar"] = zfar
        if aspect_ratio is not None:
            perspective["aspectRatio"] = aspect_ratio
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
        path.write_text(to_json(self.doc) + "\n", encoding="utf-8")
        return path


def to_json(doc):
    """Loom's canonical glTF layout (docs/scene-files.md), which Loom's own saves write too:
    one-space indents, lists of numbers kept on one line, strings as UTF-8."""
    text = json.dumps(doc, indent=1, ensure_ascii=False)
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


def from_direction(azimuth, elevation):
    """The unit vector toward a light: `azimuth` radians from +Z (the camera side) toward -X
    (the left as the cameras here see it), `elevation` radians above the floor."""
    c = math.cos(elevation)
    return [-math.sin(azimuth) * c, math.sin(elevation), math.cos(azimuth) * c]


def offset(point, direction, distance):
    return [point[i] + direction[i] * distance for i in range(3)]


SHADOW_EXTRAS = {"castShadows": True, "shadowResolution": 2048}


def add_light_at(b, kind, position, target, color=(1.0, 1.0, 1.0), intensity=None, cone=None):
    """Adds light `kind` ("directional", "spot" or "point") at `position`, shining at `target`,
    named "Sun", "Spot" or "Point" (light and node), casting 2048 shadows; the intensities,
    ranges and cones (inner, outer radians) of the shadow test scenes unless told otherwise."""
    name = {"directional": "Sun", "spot": "Spot", "point": "Point"}[kind]
    default_intensity = {"directional": 3.0, "spot": 40.0, "point": 25.0}[kind]
    light = b.add_light(name, kind, color, default_intensity if intensity is None else intensity,
                        range={"directional": None, "spot": 15.0, "point": 12.0}[kind],
                        cone=(cone or (0.45, 0.6)) if kind == "spot" else None,
                        extras=dict(SHADOW_EXTRAS))
    rotation = None if kind == "point" else look_down_from(position, target)
    return b.add_node(name, translation=[round(c, 4) for c in position], rotation=rotation,
                      light=light)


def add_main_camera(b, eye, target, aspect_ratio=1.0):
    camera = b.add_camera("Main", yfov=0.7, znear=0.1, zfar=50.0, aspect_ratio=aspect_ratio)
    return b.add_node("Main", translation=eye, rotation=look_down_from(eye, target), camera=camera)


# Per setup: the objects, the point the lights aim at, the camera, and where each light sits
# as (azimuth, elevation, distance) from the aim point ("point": an absolute position).
SHADOW_SETUPS = {
    "resting": {"aim": [0.2, 0.4, 0.0], "eye": [0.3, 1.5, 4.6], "look": [0.5, 0.4, -0.1],
                "directional": (math.radians(80), math.radians(45)),
                "spot": (math.radians(80), math.radians(55), 3.6), "point": [-1.6, 2.5, 0.6]},
    "wall": {"aim": [1.6, 0.3, -0.3], "eye": [4.0, 2.2, 2.8], "look": [1.9, 0.2, -0.5],
             "directional": (math.radians(50), math.radians(40)),
             "spot": (math.radians(50), math.radians(45), 3.6), "point": [-0.6, 2.5, 1.7]},
    "sphere": {"aim": [0.3, 0.3, 0.0], "eye": [0.75, 1.9, 4.5], "look": [0.75, 0.5, -0.1],
               "directional": (math.radians(80), math.radians(50)),
               "spot": (math.radians(80), math.radians(55), 3.5), "point": [-1.0, 2.5, 0.2]},
}


def add_setup_objects(b, setup):
    floor = b.add_material("Floor", (0.8, 0.8, 0.8, 1.0), roughness=0.8)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(10.0, 8), floor))
    if setup == "resting":
        red = b.add_material("Sphere", (0.8, 0.25, 0.2, 1.0), roughness=0.5)
        blue = b.add_material("Cube", (0.2, 0.35, 0.8, 1.0), roughness=0.5)
        b.add_node("Cube", translation=[-0.25, 0.5, 0.4],
                   rotation=quat_axis_angle((0, 1, 0), -0.4),
                   mesh=b.add_mesh("Cube", box(1.0, 1.0, 1.0), blue))
        b.add_node("Sphere", translation=[0.95, 0.5, -0.6],
                   mesh=b.add_mesh("Sphere", uv_sphere(0.5, 48, 24), red))
    elif setup == "wall":
        wall = b.add_material("Wall", (0.75, 0.7, 0.6, 1.0), roughness=0.7)
        blue = b.add_material("Cube", (0.2, 0.35, 0.8, 1.0), roughness=0.5)
        b.add_node("Wall", translation=[0.0, 1.0, 0.0],
                   mesh=b.add_mesh("Wall", box(4.0, 2.0, 0.05), wall))
        # Flush against the wall's lit face, near its right end.
        b.add_node("Cube", translation=[1.2, 0.15, 0.025 + 0.15],
                   mesh=b.add_mesh("Cube", box(0.3, 0.3, 0.3), blue))
    elif setup == "sphere":
        red = b.add_material("Sphere", (0.8, 0.25, 0.2, 1.0), roughness=0.5)
        b.add_node("Sphere", translation=[0.0, 1.0, 0.0],
                   mesh=b.add_mesh("Sphere", uv_sphere(0.6, 48, 24), red))


def shadow_test_scene(setup, kind):
    """One shadow test scene: `setup` objects, one `kind` light, the square camera "Main"."""
    b = GltfBuilder()
    add_setup_objects(b, setup)
    spec = SHADOW_SETUPS[setup]
    aim = spec["aim"]
    if kind == "point":
        position = spec["point"]
    else:
        azimuth, elevation, *distance = spec[kind]
        position = offset(aim, from_direction(azimuth, elevation), distance[0] if distance else 6.0)
    add_light_at(b, kind, position, aim)
    add_main_camera(b, spec["eye"], spec["look"])
    b.set_ambient((0.02, 0.02, 0.02))
    return b


def shadows_scene():
    """The thesis's shadow scene (fig. 8.10-8.11): a Ward sphere (ward-sphere.mat) floating over
    the parallax stone floor (stone-floor.mat), three lights, three shadows (Point: toward the
    camera, Spot: to the left, Sun: back right)."""
    b = GltfBuilder()
    floor = b.add_material("Floor", (0.75, 0.75, 0.75, 1.0), roughness=0.8,
                           extras={"material": "../materials/stone-floor.mat"})
    ball = b.add_material("Sphere", (0.8, 0.8, 0.82, 1.0), roughness=0.3,
                          extras={"material": "../materials/ward-sphere.mat"})
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(12.0, 12, repeat=4.0), floor))
    b.add_node("Sphere", translation=[0.0, 1.2, 0.0],
               mesh=b.add_mesh("Sphere", uv_sphere(0.7, 48, 24), ball))
    foot = [0.0, 0.0, 0.0]
    add_light_at(b, "point", [-0.55, 4.0, -2.0], foot, color=(1.0, 1.0, 1.0), intensity=40.0)
    add_light_at(b, "spot", [3.1, 4.5, 0.85], foot, color=(0.45, 0.6, 1.0), intensity=80.0)
    sun = offset(foot, from_direction(math.radians(45), math.radians(40)), 6.0)
    add_light_at(b, "directional", sun, foot, color=(1.0, 0.65, 0.3), intensity=1.5)
    add_main_camera(b, [0.0, 4.8, 5.9], [-0.1, 0.2, 0.2], aspect_ratio=round(16.0 / 9.0, 6))
    b.set_ambient((0.02, 0.02, 0.02))
    return b


def effects_scene():
    """The hand-written effect files on spheres: content/shaders/glossy.shader with the brick
    texture (gloss in its alpha, thesis fig. 8.1 / appendix B.1) and the table 9.1 Ward
    shader, beside a default-material sphere, over a floor, lit by a point and a sun."""
    b = GltfBuilder()
    floor = b.add_material("Floor", (0.5, 0.5, 0.5, 1.0), roughness=0.9)
    glossy = b.add_material("Glossy", (1.0, 1.0, 1.0, 1.0),
                            extras={"material": "../materials/glossy-brick.mat"})
    ward = b.add_material("Ward", (1.0, 1.0, 1.0, 1.0),
                          extras={"material": "../materials/ward-table91.mat"})
    default = b.add_material("Default", (0.8, 0.3, 0.2, 1.0), roughness=0.35)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(10.0, 8), floor))
    for name, material, x in (("Glossy", glossy, -1.4), ("Ward", ward, 0.0),
                              ("Default", default, 1.4)):
        b.add_node(name, translation=[x, 0.6, 0.0],
                   mesh=b.add_mesh(name, uv_sphere(0.6, 48, 24), material))
    add_light_at(b, "point", [-1.5, 2.6, 2.0], [0.0, 0.6, 0.0], intensity=30.0)
    sun = offset([0.0, 0.0, 0.0], from_direction(math.radians(-40), math.radians(50)), 6.0)
    add_light_at(b, "directional", sun, [0.0, 0.0, 0.0], color=(1.0, 0.9, 0.8), intensity=1.2)
    add_main_camera(b, [0.0, 1.9, 4.2], [0.0, 0.5, 0.0], aspect_ratio=round(16.0 / 9.0, 6))
    b.set_ambient((0.04, 0.04, 0.05))
    return b


def loom_material(b, name, file):
    """A glTF material that uses content/materials/`file` (the glTF's own factors are what
    a viewer without Loom shows)."""
    return b.add_material(name, (0.8, 0.8, 0.8, 1.0), extras={"material": "../materials/" + file})


def entrance_scene():
    """The thesis's entrance scene (fig. 8.7-8.9), the demo scene: a parallax stone floor, the
    brushed steel facade "Steel Wall" with a doorway, two glass doors in it ("Glass Door
    Left"/"Glass Door Right", thin boxes that cast no shadows) and a small lobby behind, two
    pillars flanking the door, and a silver sphere on a pedestal in front (fig. 8.4). Lights:
    the white point light "Point" by the door, the orange directional "Sun" from the left and
    the blue spot "Spot" on the right part of the wall, all casting shadows. The camera
    "Main" (16:9) looks at the entrance from the front, so the point light and the spot leave
    anisotropic highlights on the steel (above the door, and right of it)."""
    b = GltfBuilder()
    stone = loom_material(b, "Stone Floor", "stone-floor.mat")
    steel = loom_material(b, "Brushed Steel", "brushed-steel.mat")
    glass = b.add_material("Glass Door", (0.8, 0.9, 1.0, 0.3),
                           extras={"material": "../materials/glass-door.mat"})
    b.doc["materials"][glass]["alphaMode"] = "BLEND"
    silver = loom_material(b, "Silver", "silver.mat")
    concrete = b.add_material("Concrete", (0.5, 0.49, 0.46, 1.0), roughness=0.85)
    lobby = b.add_material("Lobby", (0.62, 0.55, 0.45, 1.0), roughness=0.9)

    # The floor runs on through the doorway into the lobby: 12 x 12, a stone texture every 3.
    b.add_node("Floor", translation=[0.0, 0.0, -0.5],
               mesh=b.add_mesh("Floor", transformed(plane(12.0, 6), uv_scale=(4.0, 4.0)), stone))
    # The facade: 12 wide, 5.5 high, 0.3 thick, its front at z = -1.85, with a 2.4 x 2.7
    # doorway in the middle; a steel texture every 2 units, continuous across the pieces.
    wall_z, half_door, door_height, top = -2.0, 1.2, 2.7, 5.5
    pieces = [((6.0 - half_door, top, 0.3), (-(6.0 + half_door) / 2.0, top / 2.0, 0.0)),
              ((6.0 - half_door, top, 0.3), ((6.0 + half_door) / 2.0, top / 2.0, 0.0)),
              ((2.0 * half_door, top - door_height, 0.3), (0.0, (top + door_height) / 2.0, 0.0))]
    b.add_node("Steel Wall", translation=[0.0, 0.0, wall_z],
               mesh=b.add_mesh("Steel Wall", merged(*(tiled_box(size, center, 0.5)
                                                      for size, center in pieces)), steel))
    # Glass doors in the middle of the wall's thickness, a finger's gap between them.
    for name, x in (("Glass Door Left", -0.6), ("Glass Door Right", 0.6)):
        b.add_node(name, translation=[x, door_height / 2.0, wall_z],
                   extras={"castShadows": False},
                   mesh=b.add_mesh(name, box(2.0 * half_door / 2.0 - 0.02, door_height - 0.02,
                                             0.04), glass))
    # The lobby behind the doorway: a back wall, two side walls and a ceiling.
    lobby_parts = [((5.0, 3.2, 0.2), (0.0, 1.6, -5.0)), ((0.2, 3.2, 3.0), (-2.5, 1.6, -3.5)),
                   ((0.2, 3.2, 3.0), (2.5, 1.6, -3.5)), ((5.2, 0.2, 3.2), (0.0, 3.3, -3.5))]
    b.add_node("Lobby", mesh=b.add_mesh("Lobby", merged(*(tiled_box(size, center, 0.5)
                                                         for size, center in lobby_parts)), lobby))
    for name, x in (("Pillar Left", -1.75), ("Pillar Right", 1.75)):
        b.add_node(name, translation=[x, top / 2.0, -1.6],
                   mesh=b.add_mesh(name, tiled_box((0.5, top, 0.5), (0, 0, 0), 0.5), concrete))
    # The silver sphere on its pedestal, front left.
    b.add_node("Pedestal", translation=[-2.9, 0.45, 0.4],
               mesh=b.add_mesh("Pedestal", tiled_box((0.7, 0.9, 0.7), (0, 0, 0), 0.5), concrete))
    b.add_node("Silver Sphere", translation=[-2.9, 1.4, 0.4],
               mesh=b.add_mesh("Silver Sphere", uv_sphere(0.5, 40, 20), silver))

    add_light_at(b, "point", [0.0, 3.0, -0.2], [0.0, 0.0, -0.2], intensity=10.0)
    add_light_at(b, "spot", [4.6, 3.9, 1.6], [3.6, 1.4, -1.85], color=(0.35, 0.5, 1.0),
                 intensity=40.0, cone=(0.25, 0.4))
    sun = offset([0.0, 0.0, 0.0], from_direction(math.radians(55), math.radians(35)), 8.0)
    add_light_at(b, "directional", sun, [0.0, 0.0, 0.0], color=(1.0, 0.55, 0.2), intensity=1.6)
    # Game code for play-testing the lighting: switches SHADOW on and off every second.
    b.add_node("Shadow Switch", extras={"behaviours": [
        {"type": "ToggleKeyword", "keyword": "SHADOW", "period": 1.0}]})
    add_main_camera(b, [0.0, 1.8, 7.6], [0.0, 1.55, -2.0], aspect_ratio=round(16.0 / 9.0, 6))
    b.set_ambient((0.03, 0.03, 0.035))
    return b


def ship_scene():
    """A space ship (fig. 8.2-8.3) with content/materials/ship.mat (the hull plating with the
    player-color mask): a stretched-sphere hull whose texture runs once around it (the two
    stripes ring the hull), swept wings, a tail fin and two engine pods, one mesh. One
    directional light and one point light; the camera "Main" (16:9) sees it from the front
    right and above."""
    b = GltfBuilder()
    ship = loom_material(b, "Ship", "ship.mat")
    floor = b.add_material("Floor", (0.3, 0.3, 0.32, 1.0), roughness=0.9)
    # The sphere's poles on the Z axis (the nose at -Z, the engines at +Z), so u runs around
    # the hull and v along it.
    along_z = ((0.75, 0, 0), (0, 0, -0.45), (0, 2.2, 0))
    hull = transformed(uv_sphere(1.0, 40, 20), along_z)
    cockpit = transformed(uv_sphere(1.0, 24, 12), ((0.32, 0, 0), (0, 0, -0.26), (0, 0.7, 0)),
                          translation=(0.0, 0.3, -0.7), uv_scale=(0.5, 0.5))
    sweep = math.radians(25)
    parts = [hull, cockpit]
    for side in (-1.0, 1.0):
        c, s = math.cos(sweep), -math.sin(sweep) * side
        wing = ((c, 0, s), (0, 1, 0), (-s, 0, c))  # turned about Y, tips swept back
        parts.append(transformed(tiled_box((2.0, 0.07, 0.8), (0, 0, 0), 0.5), wing,
                                 translation=(side * 1.55, -0.08, 0.55)))
        parts.append(transformed(cylinder(0.17, 0.9, 16), ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
                                 translation=(side * 0.55, -0.12, 1.9), uv_scale=(1.0, 0.5)))
    parts.append(transformed(tiled_box((0.07, 0.75, 0.8), (0, 0, 0), 0.5),
                             ((1, 0, 0), (0, 1, 0), (0, 0.5, 1)),  # leaning back
                             translation=(0.0, 0.6, 1.65)))
    b.add_node("Ship", translation=[0.0, 1.0, 0.0], rotation=quat_axis_angle((0, 1, 0), -1.45),
               mesh=b.add_mesh("Ship", merged(*parts), ship))
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(24.0, 4), floor))
    sun = offset([0.0, 0.0, 0.0], from_direction(math.radians(-35), math.radians(50)), 8.0)
    add_light_at(b, "directional", sun, [0.0, 0.0, 0.0], color=(1.0, 0.96, 0.9), intensity=2.0)
    add_light_at(b, "point", [-2.5, 2.6, 1.5], [0.0, 1.0, 0.0], color=(0.8, 0.85, 1.0),
                 intensity=20.0)
    add_main_camera(b, [3.4, 3.0, 5.2], [0.0, 0.9, 0.0], aspect_ratio=round(16.0 / 9.0, 6))
    b.set_ambient((0.04, 0.04, 0.05))
    return b


def magnify_scene():
    """Vertex magnification (fig. 8.6): a sphere, a torus and a cylinder with
    content/materials/magnify.mat (drawn 1.5 times their size by the vertex stage) behind the
    same three with the textured Blinn-Phong graph content/materials/glossy-graph.mat (fig.
    8.1). The magnified row stands where its enlarged shapes rest on the floor. A point light
    and a directional light; the camera "Main" (16:9) from the front, above."""
    b = GltfBuilder()
    magnify = loom_material(b, "Magnify", "magnify.mat")
    glossy = loom_material(b, "Glossy Graph", "glossy-graph.mat")
    floor = b.add_material("Floor", (0.5, 0.5, 0.5, 1.0), roughness=0.9)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(12.0, 4), floor))
    shapes = [("Sphere", uv_sphere(0.5, 32, 16), 0.5),
              ("Torus", torus(0.38, 0.14, 32, 16), 0.14),
              ("Cylinder", cylinder(0.4, 0.9, 32), 0.45)]
    for row, material, z, grow in (("Magnified", magnify, -1.5, 1.5), ("Glossy", glossy, 0.9, 1.0)):
        for (shape, geometry, rest), x in zip(shapes, (-2.2, 0.0, 2.2)):
            # The torus stands up (about X), so its hole faces the camera.
            rotation = quat_axis_angle((1, 0, 0), math.pi / 2) if shape == "Torus" else None
            height = 0.52 if shape == "Torus" else rest
            b.add_node("%s %s" % (row, shape), translation=[x, height * grow, z],
                       rotation=rotation, mesh=b.add_mesh("%s %s" % (row, shape), geometry,
                                                          material))
    add_light_at(b, "point", [-2.0, 3.2, 2.5], [0.0, 0.5, 0.0], intensity=35.0)
    sun = offset([0.0, 0.0, 0.0], from_direction(math.radians(-40), math.radians(50)), 8.0)
    add_light_at(b, "directional", sun, [0.0, 0.0, 0.0], color=(1.0, 0.92, 0.82), intensity=1.2)
    add_main_camera(b, [0.0, 3.2, 6.8], [0.0, 0.7, -0.3], aspect_ratio=round(16.0 / 9.0, 6))
    b.set_ambient((0.04, 0.04, 0.05))
    return b


SCENE_BUILDERS = {"lights": lights_scene, "shadows": shadows_scene, "effects": effects_scene,
                  "entrance": entrance_scene, "ship": ship_scene, "magnify": magnify_scene}
for _setup in SHADOW_SETUPS:
    for _kind in ("directional", "spot", "point"):
        SCENE_BUILDERS["shadow-%s-%s" % (_setup, _kind)] = (
            lambda setup=_setup, kind=_kind: shadow_test_scene(setup, kind))


def main(names):
    for name in names or SCENE_BUILDERS:
        path = SCENE_BUILDERS[name]().write(SCENES / (name + ".gltf"))
        print("wrote", path.relative_to(ROOT))


if __name__ == "__main__":
    main(sys.argv[1:])
