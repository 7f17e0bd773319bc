// `.mat` material assets: JSON naming an effect, property values and keyword switches.
//
//     { "shader": "../shaders/glossy.shader",
//       "properties": { "_Color": [1, 0.5, 0.2, 1], "_MainTex": "../textures/brick.png",
//                       "_BumpMap": {"path": "n.png", "linear": true},
//                       "_Env": {"cube": "sky.png"} },
//       "keywords": { "SHADOW": false } }
//
// or, for an instance, a parent `.mat` in place of the shader (docs/materials.md, "Material
// instances"):  { "parent": "silver.mat", "properties": { "Main Color": [0.8, 0.1, 0.1] } }
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "engine/assets.h"
#include "engine/content_file.h"
#include "engine/engine_files.h"
#include "engine/limits.h"
#include "engine/project.h"

namespace loom {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

const char* typeName(PropertyType type) {
    switch (type) {
        case PropertyType::Float: return "Float";
        case PropertyType::Range: return "Range";
        case PropertyType::Color: return "Color";
        case PropertyType::Vector: return "Vector";
        case PropertyType::Texture2D: return "2D";
        case PropertyType::Cube: return "Cube";
    }
    return "?";
}

// The type a value's JSON shape suggests, for materials whose effect did not load.
std::optional<PropertyType> shapeType(const Json& value) {
    if (value.is_number()) return PropertyType::Float;
    if (value.is_array()) return PropertyType::Color;
    if (value.is_string() || (value.is_object() && value.contains("path")))
        return PropertyType::Texture2D;
    if (value.is_object() && (value.contains("cube") || value.contains("faces")))
        return PropertyType::Cube;
    return std::nullopt;
}

bool declaresKeyword(const Effect& effect, const std::string& keyword) {
    for (const SubShader& sub : effect.subShaders)
        for (const Pass& pass : sub.passes)
            for (const KeywordSet& set : pass.keywordSets)
                if (std::count(set.keywords.begin(), set.keywords.end(), keyword)) return true;
    return false;
}

// The asset cache's key for a file (see AssetCache::key): problems it records name it.
std::string cacheKey(const fs::path& file) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(fs::absolute(file), ec);
    return ec ? file.string() : canonical.string();
}

// ": <the effect's first error>", or nothing.
std::string firstError(const EffectAsset& asset) {
    for (const Diagnostic& d : asset.problems)
        if (d.severity == Severity::Error)
            return ": " + fs::path(d.where.file).filename().string() + ":" +
                   std::to_string(d.where.line) + ": " + d.message;
    return "";
}

struct Position {
    int line = 0, column = 0;
};

// [SECTION] Reader
class MaterialReader {
public:
    MaterialReader(std::string_view text, const std::string& path, AssetCache& assets,
                   Material& into, std::vector<Diagnostic>& problems)
        : mText(text), mPath(path), mAssets(assets), mInto(into), mProblems(problems) {}

    bool read();
    void readValues(const Json& properties) {
        const Effect* effect =
            mInto.effect && mInto.effect->effect ? &*mInto.effect->effect : nullptr;
        readProperties(properties, effect);
    }

private:
    void report(DiagnosticCode code, Severity severity, Position at, std::string message) {
        mProblems.push_back(
            makeDiagnostic(code, severity, mPath, mText, at.line, at.column, std::move(message)));
    }
    void error(DiagnosticCode code, Position at, std::string message) {
        report(code, Severity::Error, at, std::move(message));
    }
    Position positionOf(size_t offset) const;
    Position locate(const std::string& key, size_t from = 0) const;
    size_t offsetOf(const std::string& key) const;

    std::optional<Json> parse();
    std::optional<fs::path> resolve(const std::string& target, Position at);
    std::shared_ptr<EffectAsset> resolveEffect(const Json& root);
    std::shared_ptr<EffectAsset> importEffect(const Json& root);
    bool readInstance(const Json& root);
    std::shared_ptr<Material> resolveParent(const Json& root);
    bool closesCycle(const std::string& parentKey) const;
    std::string parentError(const std::string& parentKey) const;
    const Property* findDeclared(const Effect& effect, const std::string& name) const;
    void readProperties(const Json& properties, const Effect* effect);
    void readProperty(const std::string& name, const Json& value, const Effect* effect);
    void readNumber(const std::string& name, const Json& value, const Property* declared);
    void readVector(const std::string& name, const Json& value, PropertyType type);
    void readTexture2D(const std::string& name, const Json& value);
    void readCube(const std::string& name, const Json& value);
    void setTexture(const std::string& name, std::shared_ptr<Texture> texture,
                    const std::vector<fs::path>& files);
    void readKeywords(const Json& keywords, const Effect* effect);

    std::string_view mText;
    std::string mPath;
    AssetCache& mAssets;
    Material& mInto;
    std::vector<Diagnostic>& mProblems;
    size_t mSection = 0;  // where "properties" or "keywords" starts, to find keys inside it
    Json mImported = Json::object();  // property values an importer made (texture paths)
    bool mInstance = false;           // the material names a parent
    std::string mTarget;  // the effect's name of the property being read (an instance may
                          // write a graph's published name, "Main Color" for _MainColor)
};

Position MaterialReader::positionOf(size_t offset) const {
    Position at{1, 1};
    for (size_t i = 0; i < offset && i < mText.size(); ++i) {
        if (mText[i] == '\n') {
            ++at.line;
            at.column = 1;
        } else {
            ++at.column;
        }
    }
    return at;
}

size_t MaterialReader::offsetOf(const std::string& key) const {
    size_t offset = mText.find("\"" + key + "\"", mSection);
    return offset == std::string_view::npos ? 0 : offset;
}

// Where `"key"` is written, for the caret under a problem; line 0 when it cannot be found.
Position MaterialReader::locate(const std::string& key, size_t from) const {
    size_t offset = mText.find("\"" + key + "\"", from);
    return offset == std::string_view::npos ? Position{} : positionOf(offset + 1);
}

std::optional<Json> MaterialReader::parse() {
    if (std::optional<TextPosition> deep = jsonTooDeep(mText, limits::kJsonDepth)) {
        error(DiagnosticCode::LimitDepth, {deep->line, deep->column},
              "arrays and objects nest deeper than " + std::to_string(limits::kJsonDepth) +
                  " levels");
        return std::nullopt;
    }
    try {
        Json root = Json::parse(mText.begin(), mText.end());
        if (root.is_object()) return root;
        error(DiagnosticCode::MaterialBadJson, {1, 1}, "a material must be a JSON object");
    } catch (const Json::parse_error& e) {
        // e.byte is 1-based and points at the character that could not be read.
        Position at = positionOf(e.byte > 0 ? e.byte - 1 : 0);
        // "[json.exception.parse_error.101] parse error at line 3, column 44: syntax error..."
        // already has its place in the diagnostic; keep what comes after it.
        std::string message = e.what();
        size_t column = message.find("column ");
        size_t detail = column == std::string::npos ? column : message.find(": ", column);
        if (detail != std::string::npos) message = message.substr(detail + 2);
        error(DiagnosticCode::MaterialBadJson, at, "invalid JSON: " + message);
    } catch (const Json::exception& e) {
        // out_of_range.406 "number overflow parsing '1e999999'": no position but the number.
        std::string message = e.what();
        size_t detail = message.find("] ");
        if (detail != std::string::npos) message = message.substr(detail + 2);
        size_t quote = message.find('\'');
        size_t end = quote == std::string::npos ? quote : message.find('\'', quote + 1);
        size_t offset = end == std::string::npos
                            ? std::string_view::npos
                            : mText.find(message.substr(quote + 1, end - quote - 1));
        error(DiagnosticCode::MaterialBadJson,
              offset == std::string_view::npos ? Position{} : positionOf(offset),
              "invalid JSON: " + message);
    }
    return std::nullopt;
}

// A path written in the material, relative to it and inside the project; nullopt (reported
// at `at`) when it reaches outside.
std::optional<fs::path> MaterialReader::resolve(const std::string& target, Position at) {
    ResolvedReference r = resolveReference(target, mPath);
    if (!r.refused) return fs::path(r.path);
    error(*r.refused, at, r.why);
    return std::nullopt;
}

bool MaterialReader::read() {
    std::optional<Json> root = parse();
    // A file that is not JSON leaves the material as it was: a broken save while editing
    // keeps the last good version drawing.
    if (!root) return false;
    mInto.values.clear();
    mInto.keywords.clear();
    mInto.parent.clear();
    mInto.unknownOverrides.clear();
    mInto.name = fs::path(mPath).stem().string();
    mInto.path = mPath;
    if (root->contains("parent")) return readInstance(*root);
    mInto.effect = resolveEffect(*root);
    const Effect* effect = mInto.effect && mInto.effect->effect ? &*mInto.effect->effect : nullptr;
    if (!mImported.empty()) readProperties(mImported, effect);
    if (root->contains("properties")) {
        mSection = offsetOf("properties");
        readProperties((*root)["properties"], effect);
    }
    if (root->contains("keywords")) {
        mSection = offsetOf("keywords");
        readKeywords((*root)["keywords"], effect);
    }
    ++mInto.revision;
    return effect != nullptr;
}

// [SECTION] Effect
std::shared_ptr<EffectAsset> MaterialReader::resolveEffect(const Json& root) {
    Position at = locate("shader");
    if (!root.contains("shader")) return importEffect(root);
    if (!root["shader"].is_string()) {
        error(DiagnosticCode::MaterialNoShader, at, "\"shader\" must be a path string");
        return nullptr;
    }
    std::string name = root["shader"].get<std::string>();
    bool builtin = name.rfind("builtin:", 0) == 0;
    std::optional<fs::path> project = builtin ? std::nullopt : resolve(name, at);
    if (!builtin && !project) return nullptr;
    fs::path file = builtin ? engineDataDir() / "shaders" / (name.substr(8) + ".shader") : *project;
    std::shared_ptr<EffectAsset> asset =
        builtin ? mAssets.builtinEffect(name.substr(8)) : mAssets.effect(file.string());
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        error(DiagnosticCode::MaterialBadShader, at, "shader \"" + name + "\" not found");
    } else if (!asset || !asset->effect) {
        error(DiagnosticCode::MaterialBadShader, at,
              "shader \"" + name + "\" has errors" + (asset ? firstError(*asset) : ""));
    }
    return asset;
}

// A material without "shader" (a graph material): the registered importer of one of its
// sections makes the effect text.
std::shared_ptr<EffectAsset> MaterialReader::importEffect(const Json& root) {
    for (const std::string& section : effectImporterSections()) {
        if (!root.contains(section)) continue;
        std::vector<Diagnostic> problems;
        std::optional<ImportedEffect> imported =
            (*findEffectImporter(section))(root[section], mPath, problems);
        for (Diagnostic& d : problems) mProblems.push_back(std::move(d));
        if (!imported) return nullptr;
        mImported = imported->properties;
        mAssets.dependsOn(mPath, imported->dependencies);
        std::shared_ptr<EffectAsset> asset = mAssets.generatedEffect(
            mPath + "#" + section, imported->text, std::move(imported->explain));
        for (const Diagnostic& d : asset->problems) mProblems.push_back(d);
        return asset;
    }
    if (root.contains("graph"))
        error(DiagnosticCode::MaterialNoShader, locate("graph"),
              "a graph material needs the shader graph plugin to compile it");
    else
        error(DiagnosticCode::MaterialNoShader, {1, 1}, "the material names no \"shader\"");
    return nullptr;
}

// [SECTION] Instances
// An instance starts as a copy of its parent's effect (the same EffectAsset: nothing is
// compiled for it), values and keywords; its own properties and keywords go over them. The
// asset cache reads it again whenever the parent reloads (AssetCache::poll).
bool MaterialReader::readInstance(const Json& root) {
    mInstance = true;
    std::shared_ptr<Material> parent = resolveParent(root);
    mInto.effect = parent ? parent->effect : nullptr;
    if (parent) {
        mInto.values = parent->values;
        mInto.keywords = parent->keywords;
        mInto.parentRevision = parent->revision;
    }
    const Effect* effect = mInto.effect && mInto.effect->effect ? &*mInto.effect->effect : nullptr;
    if (root.contains("properties")) {
        mSection = offsetOf("properties");
        readProperties(root["properties"], effect);
    }
    if (root.contains("keywords")) {
        mSection = offsetOf("keywords");
        readKeywords(root["keywords"], effect);
    }
    ++mInto.revision;
    return effect != nullptr;
}

std::shared_ptr<Material> MaterialReader::resolveParent(const Json& root) {
    Position at = locate("parent");
    if (!root["parent"].is_string()) {
        error(DiagnosticCode::MaterialBadParent, at, "\"parent\" must be a path string");
        return nullptr;
    }
    // The effect is the parent's: a "shader" or an importer's section of its own would be
    // silently unused.
    std::vector<std::string> sections = effectImporterSections();
    sections.insert(sections.begin(), {"shader", "graph"});
    for (const std::string& section : sections)
        if (root.contains(section)) {
            error(DiagnosticCode::MaterialBadParent, locate(section),
                  "an instance draws with its parent's effect: it has no \"" + section + "\"");
            return nullptr;
        }
    std::string name = root["parent"].get<std::string>();
    std::optional<fs::path> file = resolve(name, at);
    if (!file) return nullptr;
    std::string key = cacheKey(*file);
    mInto.parent = key;
    std::error_code ec;
    if (!fs::is_regular_file(*file, ec)) {
        error(DiagnosticCode::MaterialParentNotFound, at, "parent \"" + name + "\" not found");
        return nullptr;
    }
    // The cache holds a material while it reads it, so a parent that leads back here gets
    // this one, half read, and its own read reports the cycle too.
    std::shared_ptr<Material> parent =
        closesCycle(key) ? nullptr : mAssets.material(file->string());
    if (!parent || closesCycle(key)) {
        error(DiagnosticCode::MaterialParentCycle, at,
              "parent \"" + name + "\" leads back to this material through its parents");
        return nullptr;
    }
    if (!parent->effect || !parent->effect->effect) {
        error(DiagnosticCode::MaterialBadParent, at,
              "parent \"" + name + "\" has errors" + parentError(key));
        return nullptr;
    }
    return parent;
}

// Whether following parents from `parentKey` comes back to this material (or goes round a
// loop of others).
bool MaterialReader::closesCycle(const std::string& parentKey) const {
    std::string self = cacheKey(mPath);
    std::set<std::string> seen;
    for (std::string k = parentKey; !k.empty();) {
        if (k == self || !seen.insert(k).second) return true;
        std::shared_ptr<Material> m = mAssets.loadedMaterial(k);
        if (!m) return false;
        k = m->parent;
    }
    return false;
}

// ": <the parent's first error>", or nothing.
std::string MaterialReader::parentError(const std::string& parentKey) const {
    for (const Diagnostic& d : mAssets.problems())
        if (d.severity == Severity::Error && d.where.file == parentKey)
            return ": " + fs::path(d.where.file).filename().string() + ":" +
                   std::to_string(d.where.line) + ": " + d.message;
    return "";
}

// An effect's property by name or, in an instance, by its display name: the name a graph
// publishes ("Main Color") is the one its author knows.
const Property* MaterialReader::findDeclared(const Effect& effect, const std::string& name) const {
    if (const Property* p = effect.findProperty(name)) return p;
    if (!mInstance) return nullptr;
    for (const Property& p : effect.properties)
        if (p.displayName == name) return &p;
    return nullptr;
}

// [SECTION] Properties
void MaterialReader::readProperties(const Json& properties, const Effect* effect) {
    if (!properties.is_object()) {
        error(DiagnosticCode::MaterialBadValue, locate("properties"),
              "\"properties\" must be an object");
        return;
    }
    for (const auto& [name, value] : properties.items()) readProperty(name, value, effect);
}

void MaterialReader::readProperty(const std::string& name, const Json& value,
                                  const Effect* effect) {
    const Property* declared = effect ? findDeclared(*effect, name) : nullptr;
    if (effect && !declared && mInstance) {
        // Kept as written, so that a save of the instance keeps it; it draws nothing.
        report(DiagnosticCode::MaterialUnknownProperty, Severity::Warning, locate(name, mSection),
               "the parent's effect \"" + effect->name + "\" has no property " + name +
                   " (kept, unused)");
        mInto.unknownOverrides[name] = value.dump();
        return;
    }
    if (effect && !declared) {
        error(DiagnosticCode::MaterialUnknownProperty, locate(name, mSection),
              "effect \"" + effect->name + "\" has no property " + name);
        return;
    }
    mTarget = declared ? declared->name : name;
    std::optional<PropertyType> type = declared ? declared->type : shapeType(value);
    if (!type) {
        error(DiagnosticCode::MaterialBadValue, locate(name, mSection),
              name + ": a value must be a number, an array of numbers or a texture");
        return;
    }
    switch (*type) {
        case PropertyType::Float:
        case PropertyType::Range: readNumber(name, value, declared); break;
        case PropertyType::Color:
        case PropertyType::Vector: readVector(name, value, *type); break;
        case PropertyType::Texture2D: readTexture2D(name, value); break;
        case PropertyType::Cube: readCube(name, value); break;
    }
}

void MaterialReader::readNumber(const std::string& name, const Json& value,
                                const Property* declared) {
    PropertyType type = declared ? declared->type : PropertyType::Float;
    if (!value.is_number()) {
        error(DiagnosticCode::MaterialBadValue, locate(name, mSection),
              name + " is a " + typeName(type) + " property: expected a number");
        return;
    }
    float v = value.get<float>();
    if (type == PropertyType::Range && (v < declared->rangeMin || v > declared->rangeMax))
        report(DiagnosticCode::MaterialBadValue, Severity::Warning, locate(name, mSection),
               name + " = " + std::to_string(v) + " is outside its Range(" +
                   std::to_string(declared->rangeMin) + ", " + std::to_string(declared->rangeMax) +
                   ")");
    mInto.setFloat(mTarget, v);
}

void MaterialReader::readVector(const std::string& name, const Json& value, PropertyType type) {
    bool ok = value.is_array() && value.size() >= 3 && value.size() <= 4 &&
              std::all_of(value.begin(), value.end(), [](const Json& c) { return c.is_number(); });
    if (!ok) {
        error(DiagnosticCode::MaterialBadValue, locate(name, mSection),
              name + " is a " + typeName(type) + " property: expected an array of 3 or 4 numbers");
        return;
    }
    // A color without alpha is opaque; a vector without w is a direction.
    glm::vec4 v(0.0f, 0.0f, 0.0f, type == PropertyType::Color ? 1.0f : 0.0f);
    for (size_t i = 0; i < value.size(); ++i) v[int(i)] = value[i].get<float>();
    mInto.setVector(mTarget, v);
}

// [SECTION] Textures
void MaterialReader::readTexture2D(const std::string& name, const Json& value) {
    const Json* file = value.is_string() ? &value : nullptr;
    bool linear = false;
    if (value.is_object() && value.contains("path") && value["path"].is_string()) {
        file = &value["path"];
        const Json flag = value.value("linear", Json(false));
        linear = flag.is_boolean() && flag.get<bool>();
        if (!flag.is_boolean()) file = nullptr;
    }
    if (!file) {
        error(DiagnosticCode::MaterialBadValue, locate(name, mSection),
              name + " is a 2D property: expected a path or {\"path\": ..., \"linear\": true}");
        return;
    }
    std::optional<fs::path> resolved = resolve(file->get<std::string>(), locate(name, mSection));
    if (!resolved) return;
    fs::path path = *resolved;
    ColorSpace space = linear ? ColorSpace::Linear : ColorSpace::Srgb;
    setTexture(name, mAssets.texture(path.string(), space), {path});
}

void MaterialReader::readCube(const std::string& name, const Json& value) {
    std::vector<std::string> targets;
    if (value.is_object() && value.contains("cube") && value["cube"].is_string())
        targets.push_back(value["cube"].get<std::string>());
    const Json* faces = value.is_object() && value.contains("faces") ? &value["faces"] : nullptr;
    if (faces && faces->is_array() && faces->size() == 6)
        for (const Json& face : *faces)
            if (face.is_string()) targets.push_back(face.get<std::string>());
    std::vector<fs::path> files;
    for (const std::string& target : targets) {
        std::optional<fs::path> file = resolve(target, locate(name, mSection));
        if (!file) return;
        files.push_back(*file);
    }
    if (files.size() != 1 && files.size() != 6) {
        error(DiagnosticCode::MaterialBadValue, locate(name, mSection),
              name + " is a Cube property: expected {\"cube\": file} or {\"faces\": [six files]}");
        return;
    }
    std::vector<std::string> paths;
    for (fs::path& file : files) paths.push_back((file = file.lexically_normal()).string());
    setTexture(name, mAssets.cubeTexture(paths), files);
}

// The cache keeps a failed texture as a placeholder that hot reload fills in later, and
// records why it failed; those problems are repeated here, at the property's line.
void MaterialReader::setTexture(const std::string& name, std::shared_ptr<Texture> texture,
                                const std::vector<fs::path>& files) {
    std::set<std::string> keys;
    for (const fs::path& file : files) keys.insert(cacheKey(file));
    for (const Diagnostic& d : mAssets.problems()) {
        bool isTextureCode = d.code == DiagnosticCode::TextureNotFound ||
                             d.code == DiagnosticCode::TextureBadImage ||
                             d.code == DiagnosticCode::TextureBadCube;
        if (isTextureCode && keys.count(d.where.file))
            report(d.code, d.severity, locate(name, mSection),
                   name + ": " + d.where.file + ": " + d.message);
    }
    if (texture) mInto.setTexture(mTarget, std::move(texture));
}

// [SECTION] Keywords
void MaterialReader::readKeywords(const Json& keywords, const Effect* effect) {
    if (!keywords.is_object()) {
        error(DiagnosticCode::MaterialBadValue, locate("keywords"),
              "\"keywords\" must be an object of booleans");
        return;
    }
    for (const auto& [keyword, on] : keywords.items()) {
        Position at = locate(keyword, mSection);
        if (!on.is_boolean()) {
            error(DiagnosticCode::MaterialBadValue, at, keyword + " must be true or false");
            continue;
        }
        if (effect && !declaresKeyword(*effect, keyword))
            report(DiagnosticCode::MaterialUnknownKeyword, Severity::Warning, at,
                   "effect \"" + effect->name + "\" has no multi_compile keyword " + keyword);
        mInto.setKeyword(keyword, on.get<bool>());
    }
}

}  // namespace

bool parseMaterial(std::string_view json, const std::string& path, AssetCache& assets,
                   Material& into, std::vector<Diagnostic>& problems) {
    return MaterialReader(json, path, assets, into, problems).read();
}

void setMaterialValues(Material& into, const nlohmann::json& properties,
                       const std::string& materialPath, AssetCache& assets,
                       std::vector<Diagnostic>& problems) {
    MaterialReader(std::string_view(), materialPath, assets, into, problems).readValues(properties);
}

}  // namespace loom
