// glTF PBR stand-ins for Loom materials (gltf_save.h, docs/gltf.md "Materials other tools can
// see"): a glTF material that names a `.mat` is saved with a pbrMetallicRoughness derived from
// it, so that optimizers (gltfpack, gltf-transform), Blender and three.js see a textured
// material, keep its UVs and show a fair likeness. Loom itself reads the `.mat`.
//
// The stand-in is read from the material's effect properties, which an effect file declares
// and a graph's compiler writes from the graph (published values, and every texture a node
// names), with the `.mat`'s values over the defaults:
//   base colour texture  the first 2D texture that is not a normal map ("bump" default) and is
//                        read as sRGB colour
//   normal texture       the first 2D texture whose default is "bump"
//   base colour factor   the first Color property named Base Color, Main Color, Color, Albedo
//                        or Diffuse (by display or uniform name); white without one; its alpha
//                        an Opacity property's, when the material blends
//   roughness            Roughness, the mean of Roughness X and Y, or 1 - Shininess / Glossiness
//   metallic             Metallic, else 0
//   alphaMode            BLEND when the effect's first pass blends
// Textures are only named when every primitive drawn with the material has TEXCOORD_0 (the
// file stays valid). Values are compared with the file's, so an unchanged scene saves to its
// own bytes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>

#include "engine/material.h"
#include "gltf_save.h"

namespace loom::gltfsave {

namespace fs = std::filesystem;
using gltfjson::floatNumber;
using gltfjson::indexValue;

namespace {

struct StandIn {
    glm::vec4 baseColor{1.0f};
    std::string baseColorTexture, normalTexture;  // files, or empty
    float roughness = 0.5f, metallic = 0.0f;
    bool blend = false;
};

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

// A property's value: the material's, else the effect's default.
glm::vec4 valueOf(const Material& m, const Property& p) {
    auto it = m.values.find(p.name);
    if (it != m.values.end()) {
        if (const float* f = std::get_if<float>(&it->second)) return glm::vec4(*f);
        if (const glm::vec4* v = std::get_if<glm::vec4>(&it->second)) return *v;
    }
    return p.value;
}

// The file a texture property reads, or "" (a built-in default, a cube, a glTF image).
std::shared_ptr<Texture> textureOf(const Material& m, const Property& p) {
    auto it = m.values.find(p.name);
    if (it == m.values.end()) return nullptr;
    const auto* texture = std::get_if<std::shared_ptr<Texture>>(&it->second);
    if (!texture || !*texture || (*texture)->kind != TextureKind::Texture2D) return nullptr;
    std::error_code ec;
    return fs::is_regular_file((*texture)->path, ec) ? *texture : nullptr;
}

// The first property of `type` whose display or uniform name is one of `names` (lower case,
// the uniform's without its '_' and spaces), in the order of `names`.
const Property* named(const Effect& effect, PropertyType type,
                      std::initializer_list<const char*> names) {
    for (const char* name : names)
        for (const Property& p : effect.properties) {
            std::string uniform = lower(p.name);
            uniform.erase(std::remove(uniform.begin(), uniform.end(), '_'), uniform.end());
            std::string compact = std::string(name);
            compact.erase(std::remove(compact.begin(), compact.end(), ' '), compact.end());
            bool rangeLike = type == PropertyType::Float &&
                             (p.type == PropertyType::Float || p.type == PropertyType::Range);
            if ((p.type == type || rangeLike) &&
                (lower(p.displayName) == name || uniform == compact))
                return &p;
        }
    return nullptr;
}

StandIn standInFor(const Material& m) {
    StandIn s;
    const Effect& effect = *m.effect->effect;
    for (const Property& p : effect.properties) {
        if (p.type != PropertyType::Texture2D) continue;
        std::shared_ptr<Texture> texture = textureOf(m, p);
        if (!texture) continue;
        if (p.texture == "bump") {
            if (s.normalTexture.empty()) s.normalTexture = texture->path;
        } else if (s.baseColorTexture.empty() && texture->colorSpace == ColorSpace::Srgb) {
            s.baseColorTexture = texture->path;
        }
    }
    if (const Property* color = named(effect, PropertyType::Color,
                                      {"base color", "main color", "color", "albedo", "diffuse"}))
        s.baseColor = valueOf(m, *color);
    const SubShader* sub = effect.subShaders.empty() ? nullptr : &effect.subShaders.front();
    s.blend = sub && !sub->passes.empty() && sub->passes.front().state.blend &&
              sub->passes.front().state.blend->enabled;
    if (const Property* opacity = named(effect, PropertyType::Float, {"opacity", "alpha"});
        opacity && s.blend)
        s.baseColor.a = valueOf(m, *opacity).x;
    if (const Property* r = named(effect, PropertyType::Float, {"roughness"})) {
        s.roughness = valueOf(m, *r).x;
    } else if (const Property* rx = named(effect, PropertyType::Float, {"roughness x"})) {
        const Property* ry = named(effect, PropertyType::Float, {"roughness y"});
        s.roughness = (valueOf(m, *rx).x + (ry ? valueOf(m, *ry).x : valueOf(m, *rx).x)) / 2.0f;
    } else if (const Property* shine =
                   named(effect, PropertyType::Float, {"shininess", "glossiness", "smoothness"})) {
        s.roughness = 1.0f - valueOf(m, *shine).x;
    }
    if (const Property* metal = named(effect, PropertyType::Float, {"metallic", "metalness"}))
        s.metallic = valueOf(m, *metal).x;
    auto unit = [](float v) { return std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f); };
    for (int c = 0; c < 4; ++c) s.baseColor[c] = unit(s.baseColor[c]);
    s.roughness = unit(s.roughness);
    s.metallic = unit(s.metallic);
    return s;
}

// `object[key]` made `value` unless it already is.
void assign(Json& object, const std::string& key, Json value) {
    const Json* current = member(object, key);
    if (!current || *current != value) slot(object, key) = std::move(value);
}

// `object[key]` made these floats unless it already holds them (as the loader reads them).
void assignFloats(Json& object, const std::string& key, const std::vector<float>& values) {
    if (floatsOf(member(object, key), values.size()) == values) return;
    Json list = Json::array();
    for (float v : values) list.push_back(floatNumber(v));
    slot(object, key) = std::move(list);
}

void assignFloat(Json& object, const std::string& key, float value) {
    const Json* current = member(object, key);
    std::optional<double> now = current ? gltfjson::numberValue(*current) : std::nullopt;
    if (!now || float(*now) != value) slot(object, key) = floatNumber(value);
}

}  // namespace

// The texture naming image file `file` (relative to the scene), added with its image when the
// file has none.
long long SceneWriter::textureIndexFor(const std::string& file) {
    std::string uri = uriOf(fs::relative(file, fs::absolute(mDir)).generic_string());
    Json& images = slot(mRoot, "images");
    if (!images.is_array()) images = Json::array();
    long long image = -1;
    for (size_t i = 0; i < images.size() && image < 0; ++i)
        if (const Json* at = member(images[i], "uri"); at && at->is_string() && *at == uri)
            image = (long long)i;
    if (image < 0) {
        image = (long long)images.size();
        images.push_back({{"uri", uri}});
    }
    Json& textures = slot(mRoot, "textures");
    if (!textures.is_array()) textures = Json::array();
    for (size_t t = 0; t < textures.size(); ++t) {
        const Json* source = member(textures[t], "source");
        if (source && indexValue(*source) == image && !member(textures[t], "sampler"))
            return (long long)t;
    }
    textures.push_back({{"source", image}});
    return (long long)textures.size() - 1;
}

void SceneWriter::writeStandIns() {
    // What each glTF material is drawn with, and whether every primitive that uses it has UVs.
    std::map<long long, const Material*> drawnWith;
    std::map<long long, bool> allHaveUvs;
    const Json* meshes = member(mRoot, "meshes");
    for (size_t m = 0; meshes && meshes->is_array() && m < meshes->size(); ++m) {
        const Json* primitives = member((*meshes)[m], "primitives");
        for (size_t p = 0; primitives && primitives->is_array() && p < primitives->size(); ++p) {
            const Json* index = member((*primitives)[p], "material");
            const Json* attributes = member((*primitives)[p], "attributes");
            if (!index || indexValue(*index) < 0) continue;
            bool uvs = attributes && member(*attributes, "TEXCOORD_0");
            auto [it, added] = allHaveUvs.emplace(indexValue(*index), uvs);
            if (!added) it->second = it->second && uvs;
        }
    }
    for (const Node& n : mScene.nodes)
        for (const MeshRenderer& r : n.renderers)
            if (r.material && !r.material->path.empty() && r.material->effect &&
                r.material->effect->effect)
                if (long long i = materialIndexOf(*r.material); i >= 0)
                    drawnWith.emplace(i, &*r.material);
    Json* materials = mRoot.contains("materials") ? &mRoot["materials"] : nullptr;
    for (auto [index, material] : drawnWith) {
        StandIn s = standInFor(*material);
        bool uvs = allHaveUvs.count(index) && allHaveUvs[index];
        long long base =
            uvs && !s.baseColorTexture.empty() ? textureIndexFor(s.baseColorTexture) : -1;
        long long normal = uvs && !s.normalTexture.empty() ? textureIndexFor(s.normalTexture) : -1;
        materials = &mRoot["materials"];  // adding images and textures moved the root's members
        Json& entry = (*materials)[size_t(index)];
        Json& pbr = slot(entry, "pbrMetallicRoughness");
        if (!pbr.is_object()) pbr = Json::object();
        assignFloats(pbr, "baseColorFactor",
                     {s.baseColor.r, s.baseColor.g, s.baseColor.b, s.baseColor.a});
        if (base >= 0)
            assign(pbr, "baseColorTexture", {{"index", base}});
        else
            pbr.erase("baseColorTexture");
        assignFloat(pbr, "metallicFactor", s.metallic);
        assignFloat(pbr, "roughnessFactor", s.roughness);
        if (normal >= 0)
            assign(entry, "normalTexture", {{"index", normal}});
        else
            entry.erase("normalTexture");
        if (s.blend)
            assign(entry, "alphaMode", "BLEND");
        else
            entry.erase("alphaMode");
    }
}

// The glTF material whose extras.material names `material`'s file, or -1.
long long SceneWriter::materialIndexOf(const Material& material) const {
    const Json* materials = member(mRoot, "materials");
    std::error_code ec;  // as the asset cache keys its materials (linkedMaterial)
    fs::path canonical = fs::weakly_canonical(fs::absolute(material.path), ec);
    std::string key = ec ? material.path : canonical.string();
    for (size_t i = 0; materials && materials->is_array() && i < materials->size(); ++i)
        if (linkedMaterial((long long)i) == key) return (long long)i;
    return -1;
}

}  // namespace loom::gltfsave
