#pragma once
// A glTF node's transform as the loader reads it, shared with the writer: the writer keeps a
// number the file holds when the scene's value is still what the loader made of it.
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "engine/scene.h"

namespace loom {

// glTF's rotation [x, y, z, w], normalized; the identity for a zero quaternion.
inline glm::quat gltfRotation(double x, double y, double z, double w) {
    glm::quat q{float(w), float(x), float(y), float(z)};
    return glm::length(q) > 0.0f ? glm::normalize(q) : glm::quat(1, 0, 0, 0);
}

// A node's `matrix` (column major, as glTF stores it) as translation, rotation and scale.
inline Transform decomposeGltfMatrix(const double (&values)[16]) {
    Transform t;
    glm::mat4 m(1.0f);
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(values[i]);
    t.translation = glm::vec3(m[3]);
    glm::mat3 basis(m);
    t.scale = glm::vec3(glm::length(basis[0]), glm::length(basis[1]), glm::length(basis[2]));
    if (glm::determinant(basis) < 0.0f) t.scale.x = -t.scale.x;
    for (int c = 0; c < 3; ++c)
        if (t.scale[c] != 0.0f) basis[c] /= t.scale[c];
    t.rotation = glm::normalize(glm::quat_cast(basis));
    return t;
}

}  // namespace loom
