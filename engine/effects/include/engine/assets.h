#pragma once
// The asset cache: one shared copy of every effect, material and texture, keyed by path,
// with hot reload. `poll()` (the renderer calls it once per frame; it only stats files
// every 250 ms) reloads what changed on disk; a reload that fails keeps the old contents
// drawing and records the problems.
//
//     loom::AssetCache assets;
//     auto glossy = assets.material("content/materials/glossy.mat");
//     ...
//     assets.poll();   // picks up edits made in a text editor
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/effect.h"
#include "engine/image.h"
#include "engine/material.h"

namespace loom {

// What an importer makes of a section of a material document: effect-file text, property
// values the effect file cannot hold (texture paths; the `.mat` "properties" format, applied
// before the material's own), and how to explain problems found in the text later (GLSL
// errors) in terms of the source.
struct ImportedEffect {
    std::string text;
    nlohmann::json properties = nlohmann::json::object();
    std::function<void(Diagnostic&)> explain;
    // Files besides the material document the text was made from (a graph's node files):
    // what a thumbnail or a cache keyed by content must look at too.
    std::vector<std::string> dependencies;
};

// Makes an effect from a section of a material document, for materials that name no
// "shader": the shader graph plugin registers one for "graph" (the engine never knows what
// a graph is). Returns the effect, or nullopt with problems appended.
using EffectImporter = std::function<std::optional<ImportedEffect>(
    const nlohmann::json& section, const std::string& materialPath,
    std::vector<Diagnostic>& problems)>;
void registerEffectImporter(const std::string& section, EffectImporter importer);
// The section names with an importer, in registration order.
std::vector<std::string> effectImporterSections();
const EffectImporter* findEffectImporter(const std::string& section);

class AssetCache {
public:
    AssetCache();

    std::shared_ptr<EffectAsset> effect(const std::string& path);
    std::shared_ptr<Material> material(const std::string& path);
    // The material the cache holds for `path` (loaded, or being read), without reading it;
    // null when it has none.
    std::shared_ptr<Material> loadedMaterial(const std::string& path) const;
    // An instance's parents, nearest first (docs/materials.md, "Material instances"); empty
    // for a material that is no instance. Stops before a parent that is not loaded or that
    // closes a cycle.
    std::vector<std::shared_ptr<Material>> parentChain(const Material& material) const;
    std::shared_ptr<Texture> texture(const std::string& path, ColorSpace colorSpace);
    std::shared_ptr<Texture> cubeTexture(const std::vector<std::string>& paths);

    // Built-in effects in engine/shaders: "Default" (glTF PBR base color + normal map,
    // Lambert + Blinn-Phong), "Error" (magenta, drawn for failed shaders).
    std::shared_ptr<EffectAsset> builtinEffect(const std::string& name);

    // An effect made in memory (by an EffectImporter), under a key such as
    // "materials/silver.mat#graph". Calling it again with new text updates the same asset:
    // its revision grows when the text parses, and the last good effect stays otherwise.
    // `compiled` holds stages another thread compiled for its own parse of the same text,
    // `parsed` (with a VariantCompiler that does not optimize): the renderer uses them rather
    // than compile the same GLSL again.
    std::shared_ptr<EffectAsset> generatedEffect(
        const std::string& key, const std::string& text,
        std::function<void(Diagnostic&)> explain = {},
        std::shared_ptr<VariantCompiler> compiled = nullptr,
        std::shared_ptr<const Effect> parsed = nullptr);

    // Reloads changed files when at least `interval` has passed since the last check, then
    // the instances of every material reloaded (and theirs). At every call, an instance whose
    // parent changed in memory since it was read (an editor setting the parent's values) is
    // read again. Returns the paths reloaded (successfully or not).
    std::vector<std::string> poll(
        std::chrono::milliseconds interval = std::chrono::milliseconds(250));

    // A material file was renamed (the editor's asset browser): its object, which the scene
    // holds, takes the new path and is read again from there, and its loaded instances name
    // the new path as their parent. False when `from` was not loaded.
    bool renamed(const std::string& from, const std::string& to);

    // The caller wrote `path` itself and already holds what it wrote (the editor saving a
    // graph material): the next poll does not reload it.
    void wrote(const std::string& path);

    // The caller changed the material file `path` (the inspector editing an instance): it is
    // read again now, then the instances made from it, rather than at a later poll. Returns
    // the paths read, empty when `path` is not loaded.
    std::vector<std::string> reloadNow(const std::string& path);

    // An importer's dependencies of `material` (ImportedEffect::dependencies).
    void dependsOn(const std::string& material, const std::vector<std::string>& files);
    // The files `material` (loaded) is made of: its own, its effect file, its textures', its
    // importer's dependencies, its parents' files, and every engine effect loaded (the
    // renderer's own). Sorted.
    std::vector<std::string> filesOf(const Material& material) const;

    // Every effect loaded so far (for `loom check`, which compiles their variants).
    std::vector<std::shared_ptr<EffectAsset>> effects() const;

    // Every problem from the latest load of each asset, for `loom check` and the editor.
    std::vector<Diagnostic> problems() const;

    // Called after an asset was reloaded (path, ok).
    std::function<void(const std::string&, bool)> onReload;

private:
    struct Entry {
        std::filesystem::file_time_type stamp{};
        std::function<bool()> reload;  // re-reads the file into the shared object
        std::vector<Diagnostic>* problems = nullptr;
    };
    std::string key(const std::string& path) const;
    void watch(const std::string& path, std::function<bool()> reload,
               std::vector<Diagnostic>* problems);
    void readMaterial(const std::string& path, const std::shared_ptr<Material>& material);
    void reloadInstances(std::vector<std::string>& reloaded);
    void followParents(std::vector<std::string>& reloaded);

    std::map<std::string, std::shared_ptr<EffectAsset>> mEffects;
    std::map<std::string, std::shared_ptr<Material>> mMaterials;
    std::map<std::string, std::vector<Diagnostic>> mMaterialProblems;
    std::map<std::string, std::shared_ptr<Texture>> mTextures;
    std::map<std::string, std::vector<Diagnostic>> mTextureProblems;
    std::map<std::string, Entry> mWatched;
    std::map<std::string, std::vector<std::string>> mDependencies;  // by material
    std::chrono::steady_clock::time_point mLastPoll{};
};

// Parses a `.mat` JSON document (docs/materials.md) into `into` (keeping its identity, so
// hot reload updates every user). Paths inside are relative to `path`'s folder. Returns
// false when the material cannot be used; problems are appended either way.
bool parseMaterial(std::string_view json, const std::string& path, AssetCache& assets,
                   Material& into, std::vector<Diagnostic>& problems);

// Sets `into`'s values from a "properties" object as a `.mat` file writes it (textures by
// path relative to `materialPath`'s folder, `{"path", "linear"}`, `{"cube"}`), checked
// against its effect: what an importer's or an editor's values go through.
void setMaterialValues(Material& into, const nlohmann::json& properties,
                       const std::string& materialPath, AssetCache& assets,
                       std::vector<Diagnostic>& problems);

}  // namespace loom
