#pragma once
// The glTF loader's parts (loadGltfScene, engine/scene.h), shared by its files:
//
//   gltf_loader.cpp        the file as tinygltf reads it: the JSON checked first, the files
//                          it may open, what tinygltf says; then the scene read from it
//   gltf_loader_scene.cpp  nodes and their hierarchy, transforms, extras, lights, cameras,
//                          the ambient light, the shadow budget
//   gltf_loader_mesh.cpp   meshes, primitives and their attributes (gltf_accessor.h reads
//                          the accessors), materials and textures, what a material reads
//   gltf_compression.h     Draco and meshopt, decoded into tinygltf's model before the
//                          reader sees it
#include <tiny_gltf.h>

#include <glm/vec3.hpp>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/assets.h"
#include "engine/diagnostics.h"
#include "engine/project.h"
#include "engine/scene.h"

namespace loom::gltf {

// [SECTION] Helpers
// `extras[key]`, or nullptr if the extras are not an object or lack it.
inline const tinygltf::Value* extra(const tinygltf::Value& extras, const std::string& key) {
    if (!extras.IsObject() || !extras.Has(key)) return nullptr;
    return &extras.Get(key);
}

inline glm::vec3 toVec3(const std::vector<double>& v) {
    return glm::vec3(v[0], v[1], v[2]);
}

// Which optional attributes a primitive supplied in readable form (what is made when missing).
struct AttributesRead {
    bool normals = false;
    bool tangents = false;
};

// [SECTION] The reader
// The scene in a tinygltf model: the default scene's nodes (gltf_loader_scene.cpp) and what
// they draw (gltf_loader_mesh.cpp). Each problem becomes a diagnostic; what can be read is.
class GltfReader {
public:
    // `undecoded`: primitives whose compressed data did not decode (gltf_compression.h),
    // already reported; they are skipped.
    GltfReader(const std::string& path, std::string_view text, const tinygltf::Model& model,
               AssetCache& assets, std::vector<Diagnostic>& problems,
               std::set<std::pair<int, int>> undecoded = {})
        : mPath(path),
          mText(text),
          mModel(model),
          mAssets(assets),
          mProblems(problems),
          mUndecoded(std::move(undecoded)) {}

    std::unique_ptr<Scene> read();

private:
    void report(DiagnosticCode code, Severity severity, std::string message) {
        mProblems.push_back(makeDiagnostic(code, severity, mPath, {}, 0, 0, std::move(message)));
    }
    void error(DiagnosticCode code, std::string message) {
        report(code, Severity::Error, std::move(message));
    }
    void warning(DiagnosticCode code, std::string message) {
        report(code, Severity::Warning, std::move(message));
    }
    // At the line of the first `"text"` in the file, quoting it.
    void errorAt(DiagnosticCode code, std::string_view text, std::string message) {
        TextSpot at = findString(mText, text);
        mProblems.push_back(makeDiagnostic(code, Severity::Error, mPath, mText, at.line, at.column,
                                           std::move(message)));
    }

    // Accessors (gltf_accessor.h)
    std::optional<std::vector<double>> readAccessor(int index, int components,
                                                    const std::string& what);
    std::optional<std::vector<uint32_t>> readIndices(const tinygltf::Primitive& primitive,
                                                     size_t vertexCount, const std::string& what);

    // Meshes (gltf_loader_mesh.cpp)
    const std::vector<MeshRenderer>& renderersFor(int meshIndex);
    std::shared_ptr<Mesh> buildPrimitive(const tinygltf::Primitive& primitive,
                                         const std::string& what);
    size_t triangleCount(const tinygltf::Primitive& primitive, int mode) const;
    std::optional<AttributesRead> readAttributes(const tinygltf::Primitive& primitive, Mesh& mesh,
                                                 const std::string& what);
    std::optional<std::vector<double>> attribute(const tinygltf::Primitive& primitive,
                                                 const std::string& name, int components,
                                                 size_t count, const std::string& what);
    bool toTriangleList(int mode, std::vector<uint32_t>& indices, const std::string& what);
    void applyStandInTransform(int materialIndex, Mesh& mesh);
    bool castsWith(int materialIndex);
    void checkMaterialReads(const tinygltf::Primitive& primitive, const Material& material,
                            const std::string& what);

    // Materials and textures (gltf_loader_mesh.cpp)
    std::shared_ptr<Material> materialFor(int index);
    std::shared_ptr<Material> defaultMaterial();
    std::shared_ptr<Material> linkedMaterial(const tinygltf::Material& gltf, int index);
    std::shared_ptr<Material> pbrMaterial(const tinygltf::Material& gltf, int index);
    std::shared_ptr<Texture> textureFor(int textureIndex, ColorSpace colorSpace);
    void setUvTransform(Material& material, const std::string& texture, int texCoord,
                        const tinygltf::ExtensionMap& extensions);

    // Nodes, lights, cameras, the scene (gltf_loader_scene.cpp)
    void readHierarchy(Scene& scene, const std::vector<int>& roots);
    Node readNode(int index);
    Transform localTransform(const tinygltf::Node& gltf, int index);
    void readNodeExtras(const tinygltf::Value& extras, int index, Node& node);
    void readBehaviours(const tinygltf::Value& list, int index, Node& node);
    std::optional<Light> lightFor(const tinygltf::Node& gltf, int index);
    void validateLight(Light& light, int index);
    void readLightExtras(const tinygltf::Value& extras, int index, Light& light);
    std::optional<Camera> cameraFor(int index, int nodeIndex);
    std::vector<int> sceneRoots();
    void readAmbient(Scene& scene);
    void limitShadows(const Scene& scene);

    std::string mPath;
    std::string_view mText;  // the JSON, for the line of a reference
    const tinygltf::Model& mModel;
    AssetCache& mAssets;
    std::vector<Diagnostic>& mProblems;
    std::set<std::pair<int, int>> mUndecoded;  // (mesh, primitive)
    std::map<int, std::vector<MeshRenderer>> mRenderers;
    std::map<int, std::shared_ptr<Material>> mMaterials;
    std::set<int> mBadCastFlags;  // materials whose extras.castShadows was said to be wrong
    std::map<std::pair<int, ColorSpace>, std::shared_ptr<Texture>> mTextures;
    std::shared_ptr<Material> mDefaultMaterial;
    size_t mTriangles = 0;  // in the meshes read so far, against limits::kSceneTriangles
};

}  // namespace loom::gltf
