// The glTF validator's walk of a document against the schema's table
// (gltf_validate_schema.cpp): a value of the wrong type (gltf.type), a required property
// missing (gltf.required), a value not allowed (gltf.enum) or out of range (gltf.range), an
// index past its array (gltf.reference).
#include <algorithm>
#include <map>

#include "gltf/gltf_validate_internal.h"

namespace loom::gltf::validator {
namespace {

class SchemaCheck {
public:
    SchemaCheck(const Json& document, Report& report) : mDocument(document), mReport(report) {}
    void check(const Rule& rule, const Json& value, const std::string& where, bool ignored);

private:
    bool hasType(const Rule& rule, const Json& value) const;
    void checkObject(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkArray(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkNumber(const Rule& rule, const Json& value, const std::string& where, bool ignored);
    void checkIndex(const Rule& rule, int64_t index, const std::string& where, bool ignored);
    void checkName(const Rule& rule, const std::string& value, const std::string& where,
                   bool ignored);
    size_t count(std::string_view list);

    const Json& mDocument;
    Report& mReport;
    std::map<std::string_view, size_t> mCounts;
};

void SchemaCheck::check(const Rule& rule, const Json& value, const std::string& where,
                        bool ignored) {
    static const std::map<Type, const char*> kNames{
        {Type::Boolean, "a boolean"}, {Type::Integer, "an integer"}, {Type::Number, "a number"},
        {Type::String, "a string"},   {Type::Object, "an object"},   {Type::Array, "an array"}};
    ignored = ignored || rule.ignored;
    if (!hasType(rule, value))
        return mReport(DiagnosticCode::GltfType, ignored, where,
                       std::string("must be ") + kNames.at(rule.type) + ", not " + typeName(value));
    if (rule.type == Type::Object) checkObject(rule, value, where, ignored);
    if (rule.type == Type::Array) checkArray(rule, value, where, ignored);
    if (rule.type == Type::Integer || rule.type == Type::Number)
        checkNumber(rule, value, where, ignored);
    if (rule.type == Type::String)
        checkName(rule, value.get_ref<const std::string&>(), where, ignored);
}

bool SchemaCheck::hasType(const Rule& rule, const Json& value) const {
    switch (rule.type) {
        case Type::Boolean: return value.is_boolean();
        case Type::Integer: return value.is_number_integer();
        case Type::Number: return value.is_number();
        case Type::String: return value.is_string();
        case Type::Object: return value.is_object();
        case Type::Array: return value.is_array();
    }
    return false;
}

void SchemaCheck::checkObject(const Rule& rule, const Json& value, const std::string& where,
                              bool ignored) {
    for (const Field& field : rule.fields) {
        const Json* property = member(value, field.name);
        if (property)
            check(field.rule, *property, where + "/" + std::string(field.name), ignored);
        else if (field.required)  // not "'" + std::string(...): GCC 12 warns (-Wrestrict)
            mReport(DiagnosticCode::GltfRequired, ignored || field.rule.ignored, where,
                    std::string(1, '\'').append(field.name).append("' is required"));
    }
    if (!rule.element) return;
    if (value.size() < rule.minItems)
        mReport(DiagnosticCode::GltfRequired, true, where, "must not be empty");
    for (auto it = value.begin(); it != value.end(); ++it)
        check(*rule.element, it.value(), where + "/" + escapeKey(it.key()), ignored);
}

void SchemaCheck::checkArray(const Rule& rule, const Json& value, const std::string& where,
                             bool ignored) {
    if (rule.length && value.size() != rule.length)
        return mReport(DiagnosticCode::GltfType, ignored, where,
                       "must have " + std::to_string(rule.length) + " elements, not " +
                           std::to_string(value.size()));
    // An empty list draws what it holds, nothing: a warning.
    if (value.size() < rule.minItems)
        return mReport(DiagnosticCode::GltfRequired, true, where, "must not be empty");
    for (size_t i = 0; i < value.size(); ++i)
        check(*rule.element, value[i], where + "/" + std::to_string(i), ignored);
}

void SchemaCheck::checkNumber(const Rule& rule, const Json& value, const std::string& where,
                              bool ignored) {
    std::optional<int64_t> integer = asInteger(value);
    if (!rule.target.empty() && integer) return checkIndex(rule, *integer, where, ignored);
    double v = value.get<double>();
    if (!rule.codes.empty() &&
        std::find(rule.codes.begin(), rule.codes.end(), v) == rule.codes.end()) {
        std::string allowed;
        for (int code : rule.codes) allowed += (allowed.empty() ? "" : ", ") + std::to_string(code);
        return mReport(DiagnosticCode::GltfEnum, ignored, where,
                       "is " + numberText(v) + ", not one of " + allowed);
    }
    if (v < rule.minimum || (rule.aboveMinimum && v <= rule.minimum))
        return mReport(DiagnosticCode::GltfRange, ignored, where,
                       "is " + numberText(v) + ", must be " +
                           (rule.aboveMinimum ? "above " : "at least ") + numberText(rule.minimum));
    if (v > rule.maximum)
        return mReport(DiagnosticCode::GltfRange, ignored, where,
                       "is " + numberText(v) + ", must be at most " + numberText(rule.maximum));
    // Loom reads unaligned strides as well as aligned ones: a warning.
    if (rule.multipleOf && integer && *integer % rule.multipleOf != 0)
        mReport(DiagnosticCode::GltfRange, true, where,
                "is " + numberText(v) + ", not a multiple of " + std::to_string(rule.multipleOf));
}

void SchemaCheck::checkIndex(const Rule& rule, int64_t index, const std::string& where,
                             bool ignored) {
    std::string_view list = rule.target.substr(rule.target.rfind('/') + 1);
    if (index < 0)
        return mReport(rule.badIndex, ignored, where,
                       "is " + std::to_string(index) + ", an index must not be negative");
    size_t size = count(rule.target);
    if (uint64_t(index) >= size)
        mReport(rule.badIndex, ignored, where,
                "names " + std::string(list) + "[" + std::to_string(index) + "], but there " +
                    (size == 1 ? "is 1" : "are " + std::to_string(size)));
}

void SchemaCheck::checkName(const Rule& rule, const std::string& value, const std::string& where,
                            bool ignored) {
    if (rule.names.empty() ||
        std::find(rule.names.begin(), rule.names.end(), value) != rule.names.end())
        return;
    std::string allowed;
    for (std::string_view name : rule.names)
        allowed += (allowed.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    mReport(DiagnosticCode::GltfEnum, ignored, where,
            "is \"" + value + "\", not one of " + allowed);
}

size_t SchemaCheck::count(std::string_view list) {
    auto it = mCounts.find(list);
    if (it != mCounts.end()) return it->second;
    const Json* array = at(mDocument, list);
    return mCounts[list] = array && array->is_array() ? array->size() : 0;
}

}  // namespace

void checkSchema(const Json& document, Report& report) {
    SchemaCheck(document, report).check(documentRule(), document, "", false);
}

}  // namespace loom::gltf::validator
