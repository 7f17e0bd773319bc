// Picking: which node a ray hits, for the editor's clicks and game code.
#include <glm/geometric.hpp>

#include <cmath>

#include "engine/scene.h"

namespace loom {

// Moller-Trumbore against every triangle of every renderer: scenes an editor opens are small.
NodeId pickNode(const Scene& scene, glm::vec3 origin, glm::vec3 direction) {
    return pickPrimitive(scene, origin, direction).node;
}

PickHit pickPrimitive(const Scene& scene, glm::vec3 origin, glm::vec3 direction) {
    PickHit best;
    float nearest = 1e30f;
    for (NodeId id = 0; id < scene.nodes.size(); ++id) {
        glm::mat4 world = scene.worldMatrix(id);
        const std::vector<MeshRenderer>& renderers = scene.node(id).renderers;
        for (size_t primitive = 0; primitive < renderers.size(); ++primitive) {
            const MeshRenderer& r = renderers[primitive];
            if (!r.mesh) continue;
            const auto& v = r.mesh->vertices;
            const auto& idx = r.mesh->indices;
            for (size_t t = 0; t + 2 < idx.size(); t += 3) {
                if (idx[t] >= v.size() || idx[t + 1] >= v.size() || idx[t + 2] >= v.size())
                    continue;
                glm::vec3 a = glm::vec3(world * glm::vec4(v[idx[t]].position, 1.0f));
                glm::vec3 e1 = glm::vec3(world * glm::vec4(v[idx[t + 1]].position, 1.0f)) - a;
                glm::vec3 e2 = glm::vec3(world * glm::vec4(v[idx[t + 2]].position, 1.0f)) - a;
                glm::vec3 p = glm::cross(direction, e2);
                float det = glm::dot(e1, p);
                if (std::abs(det) < 1e-12f) continue;
                glm::vec3 s = origin - a;
                float u = glm::dot(s, p) / det;
                if (u < 0.0f || u > 1.0f) continue;
                glm::vec3 q = glm::cross(s, e1);
                float w = glm::dot(direction, q) / det;
                if (w < 0.0f || u + w > 1.0f) continue;
                float distance = glm::dot(e2, q) / det;
                if (distance > 0.0f && distance < nearest)
                    nearest = distance, best = {id, int(primitive)};
            }
        }
    }
    return best;
}

}  // namespace loom
