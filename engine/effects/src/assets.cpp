#include "engine/assets.h"

#include "engine/content_file.h"
#include "engine/engine_files.h"
#include "engine/limits.h"
#include "engine/project.h"
#include "engine/variants.h"

#include <algorithm>
#include <set>
#include <system_error>

namespace loom {
namespace fs = std::filesystem;

AssetCache::AssetCache() = default;

std::string AssetCache::key(const std::string& path) const {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? path : canonical.string();
}

static fs::file_time_type stampOf(const std::string& path) {
    std::error_code ec;
    auto t = fs::last_write_time(path, ec);
    return ec ? fs::file_time_type{} : t;
}

void AssetCache::watch(const std::string& path, std::function<bool()> reload,
                       std::vector<Diagnostic>* problems) {
    mWatched[path] = Entry{stampOf(path), std::move(reload), problems};
}

// [SECTION] Effects
static bool reloadEffect(EffectAsset& asset) {
    std::vector<Diagnostic> problems;
    std::optional<Effect> parsed = loadEffectFile(asset.path, problems);
    bool ok = parsed && !hasErrors(problems);
    asset.problems = std::move(problems);
    if (ok) {
        asset.effect = std::move(parsed);
        ++asset.revision;
    }
    return ok;
}

std::shared_ptr<EffectAsset> AssetCache::effect(const std::string& path) {
    std::string k = key(path);
    if (auto it = mEffects.find(k); it != mEffects.end()) return it->second;
    auto asset = std::make_shared<EffectAsset>();
    asset->path = k;
    mEffects[k] = asset;
    // The engine's own effects live outside every project; any other must lie inside its own.
    static const std::string kBuiltins = key((engineDataDir() / "shaders").string()) + "/";
    bool builtin = k.rfind(kBuiltins, 0) == 0;
    if (!builtin && !checkOpenedFile(path, asset->problems)) return asset;
    reloadEffect(*asset);
    EffectAsset* raw = asset.get();
    // A file replaced by a symlink out of the project since is not read again.
    watch(
        k,
        [raw, builtin] {
            std::vector<Diagnostic> refused;
            if (builtin || checkOpenedFile(raw->path, refused)) return reloadEffect(*raw);
            raw->problems = std::move(refused);
            return false;
        },
        &raw->problems);
    return asset;
}

std::shared_ptr<EffectAsset> AssetCache::generatedEffect(const std::string& key,
                                                         const std::string& text,
                                                         std::function<void(Diagnostic&)> explain,
                                                         std::shared_ptr<VariantCompiler> compiled,
                                                         std::shared_ptr<const Effect> parsed) {
    auto& asset = mEffects[key];
    if (!asset) {
        asset = std::make_shared<EffectAsset>();
        asset->path = key;
    }
    // The same text again (a material file read again after a change of its values only):
    // the effect and the programs built from it stay.
    if (!compiled && asset->effect && asset->problems.empty() && text == asset->text) {
        asset->explain = std::move(explain);
        return asset;
    }
    asset->text = text;
    std::vector<Diagnostic> problems;
    std::optional<Effect> parsedHere = parseEffect(text, key, defaultIncludeResolver(), problems);
    bool ok = parsedHere && !hasErrors(problems);
    if (explain)
        for (Diagnostic& d : problems) explain(d);
    asset->problems = std::move(problems);
    if (ok) {
        asset->effect = std::move(parsedHere);
        asset->explain = std::move(explain);
        asset->compiled.reset();
        if (compiled && parsed) {
            asset->compiled = std::make_shared<VariantCompiler>(false);
            asset->compiled->adopt(*compiled, *parsed, *asset->effect);
        }
        ++asset->revision;
    }
    return asset;
}

// [SECTION] Effect importers
namespace {
std::vector<std::pair<std::string, EffectImporter>>& importers() {
    static std::vector<std::pair<std::string, EffectImporter>> all;
    return all;
}
}  // namespace

void registerEffectImporter(const std::string& section, EffectImporter importer) {
    for (auto& [name, existing] : importers())
        if (name == section) {
            existing = std::move(importer);
            return;
        }
    importers().emplace_back(section, std::move(importer));
}

std::vector<std::string> effectImporterSections() {
    std::vector<std::string> names;
    for (const auto& [name, importer] : importers()) names.push_back(name);
    return names;
}

const EffectImporter* findEffectImporter(const std::string& section) {
    for (const auto& [name, importer] : importers())
        if (name == section) return &importer;
    return nullptr;
}

std::shared_ptr<EffectAsset> AssetCache::builtinEffect(const std::string& name) {
    return effect((engineDataDir() / "shaders" / (name + ".shader")).string());
}

// [SECTION] Materials
static bool reloadMaterial(const std::string& path, AssetCache& assets, Material& material,
                           std::vector<Diagnostic>& problems) {
    problems.clear();
    std::optional<std::string> text =
        readContentFile(path, limits::kTextFileBytes, "material file", problems);
    if (!text) return false;
    return parseMaterial(*text, path, assets, material, problems);
}

std::shared_ptr<Material> AssetCache::material(const std::string& path) {
    std::string k = key(path);
    if (auto it = mMaterials.find(k); it != mMaterials.end()) return it->second;
    auto material = std::make_shared<Material>();
    readMaterial(path, material);
    return material;
}

std::shared_ptr<Material> AssetCache::loadedMaterial(const std::string& path) const {
    auto it = mMaterials.find(key(path));
    return it == mMaterials.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<Material>> AssetCache::parentChain(const Material& material) const {
    std::vector<std::shared_ptr<Material>> chain;
    std::set<const Material*> seen{&material};
    for (std::string k = material.parent; !k.empty(); k = chain.back()->parent) {
        std::shared_ptr<Material> parent = loadedMaterial(k);
        if (!parent || !seen.insert(parent.get()).second) break;
        chain.push_back(parent);
    }
    return chain;
}

// Reads `path` into `material` (which takes its key as path) and watches it.
void AssetCache::readMaterial(const std::string& path, const std::shared_ptr<Material>& material) {
    std::string k = key(path);
    material->path = k;
    std::vector<Diagnostic>& problems = mMaterialProblems[k];
    mMaterials[k] = material;
    // The key follows symlinks: whether the file lies in the project is asked of the path
    // as given. A material outside it stays empty and is never read or watched.
    if (!checkOpenedFile(path, problems)) return;
    reloadMaterial(k, *this, *material, problems);
    Material* raw = material.get();
    watch(
        k,
        [this, k, raw] {
            std::vector<Diagnostic>& reloaded = mMaterialProblems[k];
            reloaded.clear();
            return checkOpenedFile(k, reloaded) && reloadMaterial(k, *this, *raw, reloaded);
        },
        &problems);
}

bool AssetCache::renamed(const std::string& from, const std::string& to) {
    std::string k = key(from);
    auto it = mMaterials.find(k);
    if (it == mMaterials.end()) return false;
    std::shared_ptr<Material> material = it->second;
    mMaterials.erase(it);
    mMaterialProblems.erase(k);
    mWatched.erase(k);
    mDependencies.erase(k);
    readMaterial(to, material);
    for (auto& [path, instance] : mMaterials)
        if (instance->parent == k) instance->parent = material->path;
    return true;
}

// [SECTION] Textures
static void replacePixels(Texture& into, const std::shared_ptr<Texture>& from) {
    if (!from) return;
    into.faces = from->faces;
    into.kind = from->kind;
    ++into.revision;
}

std::shared_ptr<Texture> AssetCache::texture(const std::string& path, ColorSpace colorSpace) {
    std::string k = key(path) + (colorSpace == ColorSpace::Linear ? "#linear" : "");
    if (auto it = mTextures.find(k); it != mTextures.end()) return it->second;
    std::vector<Diagnostic>& problems = mTextureProblems[k];
    std::shared_ptr<Texture> texture = loadTexture(key(path), colorSpace, problems);
    if (!texture) {
        // Keep a usable object so a file that appears (or is fixed) later is picked up.
        texture = std::make_shared<Texture>(*builtinTexture("white", TextureKind::Texture2D));
        texture->path = key(path);
        texture->colorSpace = colorSpace;
    }
    mTextures[k] = texture;
    Texture* raw = texture.get();
    std::string file = key(path);
    watch(
        file,
        [this, k, file, raw, colorSpace] {
            auto& p = mTextureProblems[k];
            p.clear();
            if (!checkOpenedFile(file, p)) return false;
            auto fresh = loadTexture(file, colorSpace, p);
            replacePixels(*raw, fresh);
            return fresh != nullptr;
        },
        &problems);
    return texture;
}

std::shared_ptr<Texture> AssetCache::cubeTexture(const std::vector<std::string>& paths) {
    std::vector<std::string> files;
    std::string k = "cube:";
    for (const auto& p : paths) {
        files.push_back(key(p));
        k += files.back() + ";";
    }
    if (auto it = mTextures.find(k); it != mTextures.end()) return it->second;
    std::vector<Diagnostic>& problems = mTextureProblems[k];
    std::shared_ptr<Texture> texture = loadCubeTexture(files, problems);
    if (!texture) texture = std::make_shared<Texture>(*builtinTexture("black", TextureKind::Cube));
    mTextures[k] = texture;
    Texture* raw = texture.get();
    auto reload = [this, k, files, raw] {
        auto& p = mTextureProblems[k];
        p.clear();
        for (const auto& f : files)
            if (!checkOpenedFile(f, p)) return false;
        auto fresh = loadCubeTexture(files, p);
        replacePixels(*raw, fresh);
        return fresh != nullptr;
    };
    for (const auto& f : files) watch(f, reload, &problems);
    return texture;
}

// [SECTION] What the assets are made of
std::vector<std::string> AssetCache::filesOf(const Material& material) const {
    std::set<std::string> all{material.path};
    for (const std::shared_ptr<Material>& parent : parentChain(material)) {
        std::vector<std::string> files = filesOf(*parent);
        all.insert(files.begin(), files.end());
    }
    if (material.effect && mWatched.count(material.effect->path)) all.insert(material.effect->path);
    for (const auto& [name, value] : material.values)
        if (const auto* t = std::get_if<std::shared_ptr<Texture>>(&value))
            if (*t && mWatched.count((*t)->path)) all.insert((*t)->path);
    if (auto it = mDependencies.find(material.path); it != mDependencies.end())
        all.insert(it->second.begin(), it->second.end());
    const std::string builtins = key((engineDataDir() / "shaders").string()) + "/";
    for (const auto& [path, entry] : mWatched)
        if (path.rfind(builtins, 0) == 0) all.insert(path);
    return {all.begin(), all.end()};
}

void AssetCache::dependsOn(const std::string& material, const std::vector<std::string>& files) {
    mDependencies[key(material)] = files;
}

// [SECTION] Hot reload
std::vector<std::string> AssetCache::poll(std::chrono::milliseconds interval) {
    auto now = std::chrono::steady_clock::now();
    std::vector<std::string> reloaded;
    followParents(reloaded);
    if (now - mLastPoll < interval) return reloaded;
    mLastPoll = now;
    for (auto& [path, entry] : mWatched) {
        fs::file_time_type stamp = stampOf(path);
        if (stamp == entry.stamp) continue;
        entry.stamp = stamp;
        bool ok = entry.reload();
        reloaded.push_back(path);
        if (onReload) onReload(path, ok);
    }
    reloadInstances(reloaded);
    return reloaded;
}

// An instance copied its parent's values when it was read: it is read again after the
// parent, and its own instances after it (each once, so a cycle ends).
void AssetCache::reloadInstances(std::vector<std::string>& reloaded) {
    std::set<std::string> done(reloaded.begin(), reloaded.end());
    for (size_t i = 0; i < reloaded.size(); ++i) {
        std::vector<std::string> instances;
        for (const auto& [path, material] : mMaterials)
            if (material->parent == reloaded[i] && !done.count(path)) instances.push_back(path);
        for (const std::string& path : instances) {
            auto entry = mWatched.find(path);
            if (entry == mWatched.end() || !done.insert(path).second) continue;
            bool ok = entry->second.reload();
            reloaded.push_back(path);
            if (onReload) onReload(path, ok);
        }
    }
}

// An instance whose parent's revision grew since it copied the parent's values is read again
// (its own instances then follow it in the next pass). Instances that failed to read are left
// to the file checks: in a cycle none has an effect, so this ends.
void AssetCache::followParents(std::vector<std::string>& reloaded) {
    for (size_t pass = 0; pass < mMaterials.size(); ++pass) {
        std::vector<std::string> stale;
        for (const auto& [path, material] : mMaterials) {
            if (material->parent.empty() || !material->effect) continue;
            auto parent = mMaterials.find(material->parent);
            if (parent == mMaterials.end() || parent->second->revision == material->parentRevision)
                continue;
            if (mWatched.count(path))
                stale.push_back(path);
            else  // never read from a file (outside the project): nothing to read again
                material->parentRevision = parent->second->revision;
        }
        if (stale.empty()) return;
        for (const std::string& path : stale) {
            bool ok = mWatched[path].reload();
            reloaded.push_back(path);
            if (onReload) onReload(path, ok);
        }
    }
}

std::vector<std::string> AssetCache::reloadNow(const std::string& path) {
    std::vector<std::string> reloaded;
    auto entry = mWatched.find(key(path));
    if (entry == mWatched.end() || !mMaterials.count(entry->first)) return reloaded;
    entry->second.stamp = stampOf(entry->first);
    bool ok = entry->second.reload();
    reloaded.push_back(entry->first);
    if (onReload) onReload(entry->first, ok);
    reloadInstances(reloaded);
    return reloaded;
}

void AssetCache::wrote(const std::string& path) {
    auto it = mWatched.find(key(path));
    if (it != mWatched.end()) it->second.stamp = stampOf(it->first);
}

std::vector<std::shared_ptr<EffectAsset>> AssetCache::effects() const {
    std::vector<std::shared_ptr<EffectAsset>> all;
    for (const auto& [path, asset] : mEffects) all.push_back(asset);
    return all;
}

std::vector<Diagnostic> AssetCache::problems() const {
    std::vector<Diagnostic> all;
    std::vector<const std::vector<Diagnostic>*> seen;  // a cube map watches six files
    for (const auto& [path, entry] : mWatched) {
        if (!entry.problems || std::find(seen.begin(), seen.end(), entry.problems) != seen.end())
            continue;
        seen.push_back(entry.problems);
        all.insert(all.end(), entry.problems->begin(), entry.problems->end());
    }
    return all;
}

}  // namespace loom
