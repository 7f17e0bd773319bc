#pragma once
// Saving a scene as glTF, shared by the parts of the writer: gltf_writer.cpp (which nodes go
// where, the hierarchy, the file), gltf_value_writer.cpp (a node's and a light's values),
// gltf_mesh_writer.cpp (meshes, materials, geometry made in code) and gltf_standin_writer.cpp
// (the glTF PBR stand-ins of Loom materials). docs/scene-files.md says
// what a save keeps.
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "gltf_json.h"

namespace loom::gltfsave {

using gltfjson::Json;

// [SECTION] Editing JSON the way the source wrote it
// The member `key` of `object`, or nullptr (absent, or `object` is not an object).
const Json* member(const Json& object, const std::string& key);

// `object[key]`, added where the canonical key order puts it when it is not there yet
// (make_scenes.py's order: a node's "name" first, its "children" last).
Json& slot(Json& object, const std::string& key);

// `object`'s "extras", made an object.
Json& extrasOf(Json& object);

// A relative path (or a file name) as a URI, what tinygltf decodes back to it: RFC 3986's
// unreserved characters and '/' as they are, the rest percent-encoded ('+' would become a space).
std::string uriOf(const std::string& path);

// `count` numbers as the loader reads them (float32), or nullopt when `array` is not that.
std::optional<std::vector<float>> floatsOf(const Json* array, size_t count);

// `object[key]` made `now`, where the loader read `loaded`: a number the source holds stays
// as it is written while its value is still the scene's, and an unchanged array the source
// lacks is not added.
void writeFloats(Json& object, const std::string& key, const std::vector<float>& now,
                 const std::vector<float>& loaded);
std::vector<float> components(glm::vec3 v);

// [SECTION] Nodes and lights (gltf_value_writer.cpp), each written as the scene has it now
void writeTransform(Json& node, const Transform& now);
void writeShadowFlags(Json& node, const Node& n);  // the extras the loader gives every renderer
void writeLight(Json& light, const Light& now);    // a KHR_lights_punctual light
Json cameraEntry(const Node& n);                   // for a new node's camera
// A loaded glTF camera made `now`, where the loader read it; nothing written when it is the same.
void writeCamera(Json& camera, const Camera& now);
// What the loader made of a node's extras.behaviours; the list written anew when it differs.
std::vector<BehaviourSpec> loadedBehaviours(const Json& node);
void writeBehaviours(Json& node, const std::vector<BehaviourSpec>& now);

// [SECTION] The writer
// One save: the document being edited, and where it goes.
class SceneWriter {
public:
    SceneWriter(Json& root, const Scene& scene, const std::filesystem::path& target,
                std::vector<Diagnostic>& problems)
        : mRoot(root),
          mScene(scene),
          mTarget(target),
          mDir(target.parent_path()),
          mProblems(problems) {}

    bool write();  // false (with problems) when the scene cannot be saved

    // gltf_mesh_writer.cpp
    // The glTF mesh node `n` should draw: the one `current` names when it draws that as it
    // is; its source mesh, edited in place when only `n` uses it; else a new mesh entry.
    long long meshFor(const Node& n, bool fresh, long long current);
    // Sets the editor buffer's byteLength; false when it grew past the limit.
    bool finishBuffer();
    // The `.editor.bin` to write beside the file, empty when nothing went into it.
    const std::vector<uint8_t>& bufferBytes() const { return mBuffer.bytes; }
    std::filesystem::path bufferFile() const { return mDir / bufferName(); }

private:
    void refuse(DiagnosticCode code, std::string message);
    void warn(DiagnosticCode code, std::string message);

    // gltf_writer.cpp
    void plan(const std::vector<bool>& reached);
    Json remapNodes(const Json& list) const;
    void writeNodeList(Json& object, const std::string& key, const std::vector<NodeId>& wanted);
    void writeNodes();
    void writeNode(Json& json, NodeId id);
    void writeNodeLight(Json& json, const Node& n);
    void writeFreshParts(Json& json, const Node& n);
    void writeLoadedParts(Json& json, const Node& n);
    std::set<long long> meshesDrawn() const;
    void dropMeshesNoLongerDrawn(const std::set<long long>& drawnBefore);
    void remapScenesSkinsAnimations();
    void writeAmbient();

    // gltf_standin_writer.cpp
    void writeStandIns();
    long long textureIndexFor(const std::string& file);
    long long materialIndexOf(const Material& material) const;

    // gltf_mesh_writer.cpp
    std::string linkedMaterial(long long index) const;
    long long materialIndexFor(const Material& material);
    void retarget(Json& primitive, const MeshRenderer& r);
    void noteCaster(const Json& primitive, const MeshRenderer& r);
    void writeMaterialShadowFlags();
    void writePlainly(Json& primitive, const MeshRenderer& r, const Node& n);
    std::optional<Json> geometryPrimitive(const MeshRenderer& r, const Node& n);
    Json geometryAttributes(const Mesh& mesh);
    long long bufferView(const void* data, size_t size, int target);
    long long accessor(long long view, int componentType, size_t count, const char* type);
    bool openBuffer();
    std::string bufferName() const;

    Json& mRoot;
    const Scene& mScene;
    std::filesystem::path mTarget, mDir;
    std::vector<Diagnostic>& mProblems;
    bool mRefused = false;
    long long mSceneIndex = -1;  // the scene the loader read; -1: the file has none

    // Where every node goes: source index -> output index (-1: deleted), scene node -> output
    // index, and whether it is written as a new node.
    std::vector<long long> mSourceTo, mOutput;
    std::vector<NodeId> mOwner;  // source index -> the scene node saved there, or kNoNode
    std::vector<bool> mFresh;
    bool mRenumbered = false;                  // a node was added or deleted
    std::map<long long, int> mMeshUsers;       // source mesh -> nodes written that draw it
    std::map<long long, bool> mMaterialCasts;  // glTF material -> some renderer with it casts

    struct GeometryAccessors {
        Json attributes;
        long long indices = -1;
    };
    std::map<const Mesh*, GeometryAccessors> mGeometry;
    struct Buffer {
        long long index = -1;  // in "buffers"
        std::vector<uint8_t> bytes;
    } mBuffer;
};

}  // namespace loom::gltfsave
