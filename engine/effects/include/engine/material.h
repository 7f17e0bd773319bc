#pragma once
// Materials: an effect plus property values and keywords. Loaded from `.mat` JSON assets
// (docs/materials.md) or made in code / by the glTF loader.
//
//     auto m = std::make_shared<loom::Material>();
//     m->effect = assets.effect("content/shaders/glossy.shader");
//     m->setColor("_Color", {1, 0, 0, 1});
//     m->setKeyword("SHADOW", false);   // this material draws its NOSHADOW variant
#include <glm/vec4.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "engine/effect.h"
#include "engine/image.h"

namespace loom {

class VariantCompiler;  // engine/variants.h

// An effect as the asset cache holds it: `effect` is the last version that parsed without
// errors (so drawing goes on while a broken edit is on disk); `problems` are the newest
// load's. `revision` grows on each successful reload.
struct EffectAsset {
    std::string path;
    std::optional<Effect> effect;
    std::string text;  // a generated effect's text as last given (AssetCache::generatedEffect)
    std::vector<Diagnostic> problems;
    uint64_t revision = 0;
    // Generated effects (graph materials): rewrites a problem found in the generated text so it
    // says which part of the source it comes from (the graph node). Empty for effect files.
    std::function<void(Diagnostic&)> explain;
    // Stages already compiled for this revision of `effect` (by a graph editor's worker), for
    // the renderer to start from; null when there are none.
    std::shared_ptr<VariantCompiler> compiled;
};

using MaterialValue = std::variant<float, glm::vec4, std::shared_ptr<Texture>>;

// Keyword switches set by game code: on (`true`) or explicitly off (`false`).
// Unset keywords are absent. Precedence between layers: docs/keywords.md.
using KeywordSwitches = std::map<std::string, bool>;

class Material {
public:
    std::string name;
    std::string path;  // the `.mat` file, empty for materials made in code
    std::shared_ptr<EffectAsset> effect;
    std::map<std::string, MaterialValue> values;  // overrides of the effect's defaults
    KeywordSwitches keywords;
    // An instance (docs/materials.md, "Material instances"): the parent `.mat` it names, as
    // the asset cache's key; empty for any other material. `effect`, `values` and `keywords`
    // then hold the parent's, with the instance's own values and keywords over them.
    std::string parent;
    // The parent's revision when the instance copied its values: the asset cache reads the
    // instance again when the parent's has grown since (AssetCache::poll).
    uint64_t parentRevision = 0;
    // An instance's overrides of properties its parent lacks, as the JSON text written (kept
    // for a save; they draw nothing).
    std::map<std::string, std::string> unknownOverrides;

    void setFloat(const std::string& property, float v) { set(property, v); }
    void setColor(const std::string& property, glm::vec4 v) { set(property, v); }
    void setVector(const std::string& property, glm::vec4 v) { set(property, v); }
    void setTexture(const std::string& property, std::shared_ptr<Texture> t) { set(property, t); }
    void setKeyword(const std::string& keyword, bool on) {
        keywords[keyword] = on;
        ++revision;
    }
    void clearKeyword(const std::string& keyword) {
        keywords.erase(keyword);
        ++revision;
    }

    uint64_t revision = 0;  // grows on every change

private:
    void set(const std::string& property, MaterialValue v) {
        values[property] = std::move(v);
        ++revision;
    }
};

}  // namespace loom
