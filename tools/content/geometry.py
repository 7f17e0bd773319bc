"""Geometry and rotations for the content scenes (Python 3 standard library only).

Geometry is a dict of flat lists (positions, normals, uvs) and triangle indices: plane,
uv_sphere, box, cube, torus, cylinder make shapes; transformed, merged and tiled_box shape, join
and texture them. Rotations are glTF quaternions [x, y, z, w]. Used by make_scenes.py.
"""
import math

# [SECTION] Geometry: dicts of flat lists (positions, normals, uvs) and triangle indices.
# UVs follow glTF: origin at the top left of the image, v grows downwards.
def plane(size, subdivisions, repeat=1.0):
    """A size x size floor in the XZ plane facing +Y, made of subdivisions^2 quads; its UVs
    run 0..repeat."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    n = subdivisions
    for row in range(n + 1):
        for col in range(n + 1):
            u, v = col / n, row / n
            geometry["positions"] += [(u - 0.5) * size, 0.0, (v - 0.5) * size]
            geometry["normals"] += [0.0, 1.0, 0.0]
            geometry["uvs"] += [u * repeat, v * repeat] if repeat != 1.0 else [u, v]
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


def box(width, height, depth):
    """An axis-aligned box around the origin (x: width, y: height, z: depth) with flat faces
    (4 vertices each, 24 in all), each face's UVs spanning the whole 0..1 square."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    half = (width / 2.0, height / 2.0, depth / 2.0)
    # (normal, right, up): the face's corners are (normal +- right +- up) * half.
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]
    for normal, right, up in faces:
        base = len(geometry["positions"]) // 3
        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
            sx, sy = du * 2 - 1, 1 - dv * 2
            geometry["positions"] += [half[i] * (normal[i] + sx * right[i] + sy * up[i])
                                      for i in range(3)]
            geometry["normals"] += list(normal)
            geometry["uvs"] += [du, dv]
        geometry["indices"] += [base, base + 2, base + 1, base, base + 3, base + 2]
    return geometry


def cube(size):
    """An axis-aligned cube around the origin with flat faces (4 vertices each)."""
    return box(size, size, size)


def torus(major_radius, minor_radius, segments, sides):
    """A ring around the Y axis: `segments` around the ring, `sides` around its tube; u runs
    around the ring, v around the tube."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    for seg in range(segments + 1):
        phi = 2.0 * math.pi * seg / segments
        ring = [math.cos(phi), 0.0, -math.sin(phi)]
        for side in range(sides + 1):
            theta = 2.0 * math.pi * side / sides
            n = [ring[0] * math.cos(theta), math.sin(theta), ring[2] * math.cos(theta)]
            geometry["positions"] += [ring[i] * major_radius + n[i] * minor_radius
                                      for i in range(3)]
            geometry["normals"] += n
            geometry["uvs"] += [seg / segments, side / sides]
    for seg in range(segments):
        for side in range(sides):
            a = seg * (sides + 1) + side
            b, c, d = a + 1, a + sides + 1, a + sides + 2
            geometry["indices"] += [a, c, b, b, c, d]
    return geometry


def cylinder(radius, height, segments):
    """A capped cylinder around the Y axis, centred on the origin: a smooth side (u around, v
    down) and flat caps (planar UVs)."""
    geometry = {"positions": [], "normals": [], "uvs": [], "indices": []}
    for seg in range(segments + 1):
        phi = 2.0 * math.pi * seg / segments
        n = [math.cos(phi), 0.0, -math.sin(phi)]
        for y, v in ((height / 2.0, 0.0), (-height / 2.0, 1.0)):
            geometry["positions"] += [n[0] * radius, y, n[2] * radius]
            geometry["normals"] += n
            geometry["uvs"] += [seg / segments, v]
    for seg in range(segments):
        a = seg * 2
        geometry["indices"] += [a, a + 1, a + 2, a + 2, a + 1, a + 3]
    for sign in (1.0, -1.0):
        center = len(geometry["positions"]) // 3
        geometry["positions"] += [0.0, sign * height / 2.0, 0.0]
        geometry["normals"] += [0.0, sign, 0.0]
        geometry["uvs"] += [0.5, 0.5]
        for seg in range(segments + 1):
            phi = 2.0 * math.pi * seg / segments
            c, s = math.cos(phi), -math.sin(phi)
            geometry["positions"] += [c * radius, sign * height / 2.0, s * radius]
            geometry["normals"] += [0.0, sign, 0.0]
            geometry["uvs"] += [0.5 + 0.5 * c, 0.5 + 0.5 * s * sign]
        for seg in range(segments):
            a, b = center + 1 + seg, center + 2 + seg
            geometry["indices"] += [center, a, b] if sign > 0 else [center, b, a]
    return geometry


def transformed(geometry, linear=((1, 0, 0), (0, 1, 0), (0, 0, 1)), translation=(0, 0, 0),
                uv_scale=(1.0, 1.0)):
    """`geometry` moved by p' = linear * p + translation (rows of the 3x3 `linear`), normals
    by its inverse transpose, and UVs scaled. A mirroring `linear` flips the winding back."""
    m = linear
    cof = [[m[(r + 1) % 3][(c + 1) % 3] * m[(r + 2) % 3][(c + 2) % 3] -
            m[(r + 1) % 3][(c + 2) % 3] * m[(r + 2) % 3][(c + 1) % 3] for c in range(3)]
           for r in range(3)]  # the cofactor matrix: the inverse transpose times det
    det = sum(m[0][c] * cof[0][c] for c in range(3))
    out = {"positions": [], "normals": [], "uvs": [], "indices": list(geometry["indices"])}
    p, n = geometry["positions"], geometry["normals"]
    for i in range(0, len(p), 3):
        out["positions"] += [sum(m[r][c] * p[i + c] for c in range(3)) + translation[r]
                             for r in range(3)]
        t = [sum(cof[r][c] * n[i + c] for c in range(3)) * (1.0 if det > 0 else -1.0)
             for r in range(3)]
        length = math.sqrt(sum(c * c for c in t))
        out["normals"] += [c / length for c in t]
    uv = geometry["uvs"]
    for i in range(0, len(uv), 2):
        out["uvs"] += [uv[i] * uv_scale[0], uv[i + 1] * uv_scale[1]]
    if det < 0:
        idx = out["indices"]
        for i in range(0, len(idx), 3):
            idx[i + 1], idx[i + 2] = idx[i + 2], idx[i + 1]
    return out


def merged(*geometries):
    """One geometry holding all of `geometries` (one mesh, one draw)."""
    out = {"positions": [], "normals": [], "uvs": [], "indices": []}
    for g in geometries:
        base = len(out["positions"]) // 3
        for key in ("positions", "normals", "uvs"):
            out[key] += g[key]
        out["indices"] += [i + base for i in g["indices"]]
    return out


def tiled_box(size, center, uvs_per_unit):
    """box(*size) moved to `center`, with UVs measured in the node's space: `uvs_per_unit`
    texture repeats per unit along each face's right and up directions, so that boxes side by
    side (the pieces of a wall) continue each other's texture, and the texels stay square."""
    g = box(*size)
    p = [g["positions"][i:i + 3] for i in range(0, len(g["positions"]), 3)]
    g["positions"] = [p[v][i] + center[i] for v in range(len(p)) for i in range(3)]
    uvs = []
    for face in range(6):
        p0, p1, p3 = (g["positions"][(face * 4 + k) * 3:(face * 4 + k) * 3 + 3] for k in (0, 1, 3))
        right = [p1[i] - p0[i] for i in range(3)]
        up = [p0[i] - p3[i] for i in range(3)]
        right = [c / math.sqrt(sum(x * x for x in right)) for c in right]
        up = [c / math.sqrt(sum(x * x for x in up)) for c in up]
        for k in range(4):
            q = g["positions"][(face * 4 + k) * 3:(face * 4 + k) * 3 + 3]
            uvs += [round(sum(q[i] * right[i] for i in range(3)) * uvs_per_unit, 6),
                    round(-sum(q[i] * up[i] for i in range(3)) * uvs_per_unit, 6)]
    g["uvs"] = uvs
    return g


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
