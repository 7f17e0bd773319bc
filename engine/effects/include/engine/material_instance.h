#pragma once
// A material instance's file as an editor changes it (docs/materials.md, "Material
// instances"): the parent it names, its overrides and its keywords, in the order the file has
// them, and the text a save writes. The asset cache reads instances (parseMaterial); this is
// the other direction, and what the inspector's overrides and Revert to Parent go through.
//
//     auto file = loom::InstanceFile::parse(text);     // nullopt: no instance
//     file->setOverride(*property, loom::numberArray({0.8f, 0.1f, 0.1f}), true);
//     loom::writeFileAtomically(path, file->text());   // engine/content_file.h
//
// The text is canonical: the same file always gives the same bytes, one override and one
// keyword per line, so that a change of one value is a one-line diff, and a file Loom wrote
// saves unchanged byte for byte.
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/effect.h"

namespace loom {

class InstanceFile {
public:
    using Json = nlohmann::ordered_json;

    // A new instance of the material at `parent` (a path relative to the instance's folder,
    // '/'-separated), overriding nothing.
    static InstanceFile of(const std::string& parent);
    // The instance `text` holds, or nullopt when it is no JSON object naming a string
    // "parent" (parseMaterial says what is wrong with it).
    static std::optional<InstanceFile> parse(std::string_view text);

    std::string parent() const;  // as written
    // The value the file sets for `property`, under its name or its display name; null when
    // it inherits it.
    const Json* overrideOf(const Property& property) const;
    // Sets the override of `property`: in place when the file has one (under whichever name
    // it uses), else last, under its display name when `byDisplayName` (a graph's published
    // name) and its name otherwise.
    void setOverride(const Property& property, Json value, bool byDisplayName);
    // Removes the override (Revert to Parent). False when the file had none.
    bool revert(const Property& property);

    // The file's keyword switch for `keyword`, if it sets one.
    std::optional<bool> keyword(const std::string& keyword) const;
    void setKeyword(const std::string& keyword, bool on);
    bool clearKeyword(const std::string& keyword);

    std::string text() const;  // what a save writes

private:
    Json mRoot = Json::object();
};

// A float as JSON with the fewest digits that give it back (0.8f is 0.8, not
// 0.800000011920929): what an edited value is written as.
nlohmann::ordered_json jsonNumber(float value);
nlohmann::ordered_json numberArray(std::initializer_list<float> values);

}  // namespace loom
