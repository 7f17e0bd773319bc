// glTF validation in the Khronos validator's classes (docs/gltf.md): the raw JSON against a
// table of the glTF 2.0 schema (types, required properties, enums, ranges, references), a few
// rules across objects (the scene, texture coordinates, min/max, extensions, versions), and
// the accessor data as tinygltf read it (non-finite values, min/max, unit vectors). Here the
// entry point, which runs them in turn, and the JSON helpers they share; each check is in a
// file of its own (gltf_validate_internal.h).
#include "gltf/gltf_validate.h"

#include <cmath>
#include <map>

#include "gltf/gltf_validate_internal.h"

namespace loom {
namespace gltf::validator {
namespace {

// [SECTION] The entry point
void validate(const std::string& path, const Json& document, const tinygltf::Model* model,
              std::vector<Diagnostic>& problems, const std::set<int>& lossy) {
    std::set<std::string> loaderReported;
    if (model) loaderReported = loaderReports(document, *model);
    Report report(path, problems, loaderReported);
    checkExtensions(document, report);  // first: a file Loom cannot read says so first
    checkSchema(document, report);
    checkVersion(document, report);
    checkBoundsDeclared(document, report);
    checkTexcoords(document, report);
    checkTangentSpace(document, report);
    checkRotations(document, report);
    if (model) checkAccessorData(document, *model, lossy, report);
}

}  // namespace

// [SECTION] JSON helpers
const Json* member(const Json& object, std::string_view key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

const Json* arrayMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    return value && value->is_array() ? value : nullptr;
}

std::optional<int64_t> asInteger(const Json& value) {
    if (value.is_number_unsigned()) {
        uint64_t u = value.get<uint64_t>();
        return u > uint64_t(std::numeric_limits<int64_t>::max())
                   ? std::numeric_limits<int64_t>::max()
                   : int64_t(u);
    }
    if (value.is_number_integer()) return value.get<int64_t>();
    return std::nullopt;
}

std::optional<int64_t> integerMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    return value ? asInteger(*value) : std::nullopt;
}

std::optional<double> numberMember(const Json& object, std::string_view key) {
    const Json* value = member(object, key);
    if (!value || !value->is_number()) return std::nullopt;
    return value->get<double>();
}

const Json* at(const Json& document, std::string_view pointer) {
    const Json* value = &document;
    while (value && pointer.size() > 1) {
        size_t end = pointer.find('/', 1);
        std::string_view key = pointer.substr(1, end == std::string_view::npos ? end : end - 1);
        if (value->is_array()) {
            size_t i = 0;
            for (char c : key) i = i * 10 + size_t(c - '0');
            value = i < value->size() ? &(*value)[i] : nullptr;
        } else {
            value = member(*value, key);
        }
        pointer = end == std::string_view::npos ? std::string_view{} : pointer.substr(end);
    }
    return value;
}

std::string escapeKey(std::string_view key) {
    std::string out;
    for (char c : key) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
}

std::string typeName(const Json& value) {
    if (value.is_number_integer()) return "an integer";
    if (value.is_number()) return "a number";
    if (value.is_boolean()) return "a boolean";
    if (value.is_string()) return "a string";
    if (value.is_array()) return "an array";
    if (value.is_object()) return "an object";
    return "null";
}

std::string numberText(double value) {
    Json json = value;
    if (value == std::floor(value) && std::abs(value) < 1e15) json = int64_t(value);
    return json.dump();
}

int componentsOf(const Json& accessor) {
    static const std::map<std::string_view, int> kComponents{
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
        {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    const Json* type = member(accessor, "type");
    if (!type || !type->is_string()) return 0;
    auto it = kComponents.find(type->get_ref<const std::string&>());
    return it == kComponents.end() ? 0 : it->second;
}

}  // namespace gltf::validator

void validateGltf(const std::string& path, const nlohmann::json& document,
                  const tinygltf::Model* model, std::vector<Diagnostic>& problems,
                  const std::set<int>& lossy) {
    if (!document.is_object()) return;
    try {
        gltf::validator::validate(path, document, model, problems, lossy);
    } catch (const std::exception& e) {  // a bug, not the content: say so and go on
        problems.push_back(makeDiagnostic(DiagnosticCode::GltfParse, Severity::Warning, path, {}, 0,
                                          0, std::string("validation stopped: ") + e.what()));
    }
}

}  // namespace loom
