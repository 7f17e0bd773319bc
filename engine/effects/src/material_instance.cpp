// Material instance files as the editor writes them (material_instance.h): parsed into an
// ordered JSON object, changed by property, and written in one canonical layout.
#include "engine/material_instance.h"

#include <charconv>
#include <cstdlib>

#include "engine/content_file.h"
#include "engine/limits.h"

namespace loom {
namespace {

using Json = InstanceFile::Json;

// One line: `{"a": 1, "b": [0.8, 0.1]}`, as the other `.mat` files write small values.
void writeInline(const Json& value, std::string& out) {
    if (!value.is_structured()) {
        out += value.dump();
        return;
    }
    bool object = value.is_object();
    out += object ? '{' : '[';
    const char* separator = "";
    for (auto it = value.begin(); it != value.end(); ++it) {
        out += separator;
        separator = ", ";
        if (object) out += Json(it.key()).dump() + ": ";
        writeInline(*it, out);
    }
    out += object ? '}' : ']';
}

// The sections an editor changes one entry at a time: an entry per line.
bool listedByLine(const std::string& key, const Json& value) {
    return (key == "properties" || key == "keywords") && value.is_object() && !value.empty();
}

}  // namespace

InstanceFile InstanceFile::of(const std::string& parent) {
    InstanceFile file;
    file.mRoot["parent"] = parent;
    file.mRoot["properties"] = Json::object();
    return file;
}

std::optional<InstanceFile> InstanceFile::parse(std::string_view text) {
    if (jsonTooDeep(text, limits::kJsonDepth)) return std::nullopt;
    Json root = Json::parse(text.begin(), text.end(), nullptr, false);
    if (root.is_discarded() || !root.is_object() || !root.contains("parent") ||
        !root["parent"].is_string())
        return std::nullopt;
    for (const char* section : {"properties", "keywords"})
        if (root.contains(section) && !root[section].is_object()) return std::nullopt;
    InstanceFile file;
    file.mRoot = std::move(root);
    return file;
}

std::string InstanceFile::parent() const {
    return mRoot["parent"].get<std::string>();
}

// [SECTION] Overrides
const Json* InstanceFile::overrideOf(const Property& property) const {
    auto properties = mRoot.find("properties");
    if (properties == mRoot.end()) return nullptr;
    for (const std::string* name : {&property.name, &property.displayName})
        if (auto it = properties->find(*name); it != properties->end()) return &*it;
    return nullptr;
}

void InstanceFile::setOverride(const Property& property, Json value, bool byDisplayName) {
    Json& properties = mRoot["properties"];
    if (properties.is_null()) properties = Json::object();
    for (const std::string* name : {&property.name, &property.displayName})
        if (auto it = properties.find(*name); it != properties.end()) {
            *it = std::move(value);
            return;
        }
    bool display = byDisplayName && !property.displayName.empty();
    properties[display ? property.displayName : property.name] = std::move(value);
}

bool InstanceFile::revert(const Property& property) {
    auto properties = mRoot.find("properties");
    if (properties == mRoot.end()) return false;
    for (const std::string* name : {&property.name, &property.displayName})
        if (properties->erase(*name)) return true;
    return false;
}

// [SECTION] Keywords
std::optional<bool> InstanceFile::keyword(const std::string& keyword) const {
    auto keywords = mRoot.find("keywords");
    if (keywords == mRoot.end()) return std::nullopt;
    auto it = keywords->find(keyword);
    if (it == keywords->end() || !it->is_boolean()) return std::nullopt;
    return it->get<bool>();
}

void InstanceFile::setKeyword(const std::string& keyword, bool on) {
    Json& keywords = mRoot["keywords"];
    if (keywords.is_null()) keywords = Json::object();
    keywords[keyword] = on;
}

bool InstanceFile::clearKeyword(const std::string& keyword) {
    auto keywords = mRoot.find("keywords");
    return keywords != mRoot.end() && keywords->erase(keyword) > 0;
}

// [SECTION] Text
std::string InstanceFile::text() const {
    std::string out = "{\n";
    const char* separator = "";
    for (auto it = mRoot.begin(); it != mRoot.end(); ++it) {
        out += separator;
        separator = ",\n";
        out += "  " + Json(it.key()).dump() + ": ";
        if (!listedByLine(it.key(), *it)) {
            writeInline(*it, out);
            continue;
        }
        out += "{\n";
        const char* entrySeparator = "";
        for (auto entry = it->begin(); entry != it->end(); ++entry) {
            out += entrySeparator;
            entrySeparator = ",\n";
            out += "    " + Json(entry.key()).dump() + ": ";
            writeInline(*entry, out);
        }
        out += "\n  }";
    }
    return out + "\n}\n";
}

Json jsonNumber(float value) {
    char digits[32];
    auto [end, ec] = std::to_chars(digits, digits + sizeof digits - 1, value);
    if (ec != std::errc()) return Json(double(value));
    *end = '\0';
    return Json(std::strtod(digits, nullptr));
}

Json numberArray(std::initializer_list<float> values) {
    Json array = Json::array();
    for (float v : values) array.push_back(jsonNumber(v));
    return array;
}

}  // namespace loom
