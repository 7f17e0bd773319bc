#pragma once
// The parts of the glTF validator (gltf_validate.h), one job to a file:
//
//   gltf_validate.cpp         the entry point: what runs, in which order; the JSON helpers
//   gltf_validate_schema.cpp  the table of the glTF 2.0 schema
//   gltf_validate_walk.cpp    the document against the table: types, required properties,
//                             enums, ranges, references
//   gltf_validate_loader.cpp  where the loader reports a problem itself (not told twice)
//   gltf_validate_rules.cpp   rules across objects: extensions, the version, min/max declared,
//                             texture coordinates, tangent spaces, rotations
//   gltf_validate_data.cpp    the accessor data: non-finite values, min/max, unit vectors
//
// Every access to the JSON is checked first (is_xxx, find): nothing here throws on content.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "engine/diagnostics.h"

namespace tinygltf {
class Model;
}

namespace loom::gltf::validator {

using Json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// [SECTION] The schema (gltf_validate_schema.cpp)
// A table of what glTF 2.0 allows where (the parts of its JSON schema an engine cares
// about); properties it does not name are let be, extensions other than
// KHR_lights_punctual too.
enum class Type { Boolean, Integer, Number, String, Object, Array };

struct Field;
struct Rule {
    Type type = Type::Object;
    std::string_view target;  // Integer: an index into this array
    DiagnosticCode badIndex = DiagnosticCode::GltfReference;
    std::vector<Field> fields;               // Object: its properties
    std::shared_ptr<const Rule> element;     // Array: each element; Object: each value
    size_t minItems = 0;                     // Array, Object with `element`
    size_t length = 0;                       // Array: exactly this many (0: any)
    std::vector<int> codes;                  // Integer: the values allowed (empty: any)
    std::vector<std::string_view> names;     // String: the values allowed (empty: any)
    double minimum = -kInf, maximum = kInf;  // Integer, Number
    bool aboveMinimum = false;               // the minimum itself is not allowed
    int multipleOf = 0;                      // Integer
    bool ignored = false;                    // Loom never reads it: its problems are warnings
};

struct Field {
    std::string_view name;
    Rule rule;
    bool required = false;
};

// What glTF 2.0 allows in a document, from the top.
const Rule& documentRule();

// [SECTION] JSON helpers (gltf_validate.cpp)
// A member of an object (nullptr if `object` is none or lacks it); one that is an array.
const Json* member(const Json& object, std::string_view key);
const Json* arrayMember(const Json& object, std::string_view key);
// An integer (a huge unsigned one as the largest int64), or nullopt for anything else.
std::optional<int64_t> asInteger(const Json& value);
std::optional<int64_t> integerMember(const Json& object, std::string_view key);
std::optional<double> numberMember(const Json& object, std::string_view key);
// The value at a pointer made of plain keys and indices ("/extensions/KHR_lights_punctual").
const Json* at(const Json& document, std::string_view pointer);
// A key as a JSON pointer writes it ("~" as "~0", "/" as "~1").
std::string escapeKey(std::string_view key);
// "an integer", "a string", ... for a message.
std::string typeName(const Json& value);
// A number for a message: whole numbers without a fraction.
std::string numberText(double value);
// Components per element of an accessor (its "type"), 0 for an unknown type.
int componentsOf(const Json& accessor);

// [SECTION] What the loader reports itself (gltf_validate_loader.cpp)
// The JSON pointers where the loader, on the parts of the file it reads, reports a problem in
// its own words (gltf.bad_node, gltf.bad_mesh, gltf.bad_accessor, ...): the validator says
// nothing there, so that nothing is told twice. `model` is tinygltf's reading of `document`.
std::set<std::string> loaderReports(const Json& document, const tinygltf::Model& model);

// [SECTION] Reporting (what every check reports through)
class Report {
public:
    // `loaderReports`: the pointers where the loader already reports the problem.
    Report(const std::string& path, std::vector<Diagnostic>& problems,
           const std::set<std::string>& loaderReports)
        : mPath(path), mProblems(problems), mLoaderReports(loaderReports) {}

    // `ignored`: the value is one Loom never reads, so the problem is a warning.
    void operator()(DiagnosticCode code, bool ignored, const std::string& pointer,
                    const std::string& message) {
        add(code, ignored ? Severity::Warning : Severity::Error, pointer, message);
    }
    void add(DiagnosticCode code, Severity severity, const std::string& pointer,
             const std::string& message) {
        if (mLoaderReports.count(pointer)) return;
        mProblems.push_back(makeDiagnostic(code, severity, mPath, {}, 0, 0,
                                           (pointer.empty() ? "/" : pointer) + ": " + message));
    }

private:
    const std::string& mPath;
    std::vector<Diagnostic>& mProblems;
    const std::set<std::string>& mLoaderReports;
};

// [SECTION] The checks
// The document against documentRule() (gltf_validate_walk.cpp).
void checkSchema(const Json& document, Report& report);

// Rules across objects (gltf_validate_rules.cpp).
// Calls `visit(primitive, "/meshes/m/primitives/p")` for every primitive object.
void forEachPrimitive(const Json& document,
                      const std::function<void(const Json&, const std::string&)>& visit);
void checkExtensions(const Json& document, Report& report);
void checkVersion(const Json& document, Report& report);
void checkBoundsDeclared(const Json& document, Report& report);
void checkTexcoords(const Json& document, Report& report);
void checkTangentSpace(const Json& document, Report& report);
void checkRotations(const Json& document, Report& report);

// The accessor data as tinygltf read it, and as the compressed files decoded
// (gltf_validate_data.cpp); the min and max of the `lossy` ones are not compared with it.
void checkAccessorData(const Json& document, const tinygltf::Model& model,
                       const std::set<int>& lossy, Report& report);

}  // namespace loom::gltf::validator
