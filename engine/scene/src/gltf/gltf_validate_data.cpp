// The glTF validator's checks of the accessor data as tinygltf read it: NaN and infinity
// (gltf.non_finite), min and max against the data (gltf.bounds), normals and tangents of unit
// length (gltf.non_unit). Read with the loader's decoder (gltf_accessor.h), one element at a
// time and with the sparse substitutions applied; what it cannot open, the loader or the
// schema says why.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "gltf/gltf_accessor.h"
#include "gltf/gltf_validate_internal.h"

namespace loom::gltf::validator {
namespace {

using gltf::AccessorData;

// What one pass over an accessor's elements found.
struct AccessorStats {
    size_t nonFinite = 0;
    size_t firstNonFinite = 0;  // element
    double firstBad = 0;
    std::vector<double> min, max;  // per component, of the finite values
    size_t notUnit = 0, badSign = 0;
};

// How a mesh uses an accessor: the first attribute naming it.
struct AccessorUse {
    std::string pointer;   // "/meshes/0/primitives/0/attributes/NORMAL"
    std::string semantic;  // "NORMAL"
};

// `unit`: the xyz of every element must be unit length; `sign`: its w 1 or -1.
void addElement(const AccessorData& r, const double* v, size_t i, bool unit, bool sign,
                AccessorStats& s) {
    double length = 0;
    for (int c = 0; c < r.components; ++c) {
        if (!std::isfinite(v[c])) {
            if (s.nonFinite++ == 0) s.firstNonFinite = i, s.firstBad = v[c];
            continue;
        }
        s.min[size_t(c)] = std::min(s.min[size_t(c)], v[c]);
        s.max[size_t(c)] = std::max(s.max[size_t(c)], v[c]);
        double n = r.normalized ? gltf::normalizedValue(v[c], r.componentType) : v[c];
        if (c < 3) length += n * n;
        if (c == 3 && sign && n != 1.0 && n != -1.0) ++s.badSign;
    }
    if (unit && std::isfinite(length) && std::abs(std::sqrt(length) - 1.0) > 0.00674) ++s.notUnit;
}

AccessorStats gather(const AccessorData& r, const std::string& semantic) {
    AccessorStats s;
    s.min.assign(size_t(r.components), kInf);
    s.max.assign(size_t(r.components), -kInf);
    bool unit =
        (semantic == "NORMAL" && r.components == 3) || (semantic == "TANGENT" && r.components == 4);
    bool sign = semantic == "TANGENT" && r.components == 4;
    std::vector<double> v(size_t(r.components));
    for (size_t i = 0; i < r.count; ++i) {
        r.readStored(i, v.data());
        addElement(r, v.data(), i, unit, sign, s);
    }
    return s;
}

std::map<size_t, AccessorUse> attributeUses(const Json& document) {
    std::map<size_t, AccessorUse> uses;
    forEachPrimitive(document, [&](const Json& primitive, const std::string& where) {
        const Json* attributes = member(primitive, "attributes");
        if (!attributes || !attributes->is_object()) return;
        for (auto it = attributes->begin(); it != attributes->end(); ++it) {
            std::optional<int64_t> index = asInteger(it.value());
            if (index && *index >= 0)
                uses.emplace(size_t(*index),
                             AccessorUse{where + "/attributes/" + escapeKey(it.key()), it.key()});
        }
    });
    return uses;
}

class DataCheck {
public:
    DataCheck(const Json& document, const tinygltf::Model& model, const std::set<int>& lossy,
              Report& report)
        : mDocument(document),
          mModel(model),
          mLossy(lossy),
          mReport(report),
          mUses(attributeUses(document)) {}
    void run();

private:
    void reportFinite(size_t index, const AccessorStats& stats);
    void reportBound(size_t index, const AccessorData& r, const AccessorStats& stats, bool isMax);
    void reportUnit(const AccessorUse& use, size_t count, const AccessorStats& stats);

    const Json& mDocument;
    const tinygltf::Model& mModel;
    const std::set<int>& mLossy;
    Report& mReport;
    std::map<size_t, AccessorUse> mUses;
};

void DataCheck::run() {
    const Json* accessors = arrayMember(mDocument, "accessors");
    size_t count = std::min(mModel.accessors.size(), accessors ? accessors->size() : 0);
    for (size_t i = 0; i < count; ++i) {
        gltf::AccessorProblem problem;
        std::optional<AccessorData> reader = AccessorData::open(mModel, int(i), problem);
        if (!reader) continue;
        auto use = mUses.find(i);
        AccessorStats stats = gather(*reader, use != mUses.end() ? use->second.semantic : "");
        reportFinite(i, stats);
        if (!mLossy.count(int(i))) {
            reportBound(i, *reader, stats, false);
            reportBound(i, *reader, stats, true);
        }
        if (use != mUses.end()) reportUnit(use->second, reader->count, stats);
    }
}

// NaN and infinity: an error in what a mesh draws, a warning elsewhere (animations, skins).
void DataCheck::reportFinite(size_t index, const AccessorStats& s) {
    if (s.nonFinite == 0) return;
    std::string value = std::isnan(s.firstBad) ? "NaN" : s.firstBad > 0 ? "+infinity" : "-infinity";
    mReport(DiagnosticCode::GltfNonFinite, !mUses.count(index),
            "/accessors/" + std::to_string(index),
            "element " + std::to_string(s.firstNonFinite) + " is " + value + " (" +
                std::to_string(s.nonFinite) + (s.nonFinite == 1 ? " value" : " values") +
                " not finite)");
}

// The declared min or max is the data's, compared as the data's type (float32 for floats,
// the stored integers for normalized ones, as the Khronos validator does).
void DataCheck::reportBound(size_t index, const AccessorData& r, const AccessorStats& s,
                            bool isMax) {
    const Json* bound = arrayMember(mDocument["accessors"][index], isMax ? "max" : "min");
    if (!bound || bound->size() != size_t(r.components)) return;
    bool isFloat = r.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    for (size_t c = 0; c < size_t(r.components); ++c) {
        const Json& declared = (*bound)[c];
        double actual = isMax ? s.max[c] : s.min[c];
        if (!declared.is_number() || !std::isfinite(actual)) continue;
        double want = isFloat ? double(float(declared.get<double>())) : declared.get<double>();
        if (want == actual) continue;
        return mReport(
            DiagnosticCode::GltfBounds, true,
            "/accessors/" + std::to_string(index) + (isMax ? "/max/" : "/min/") + std::to_string(c),
            std::string(isMax ? "max" : "min") + " is " + numberText(want) + ", the data's " +
                (isMax ? "maximum" : "minimum") + " is " + numberText(actual));
    }
}

// Normals and tangents are unit vectors, a tangent's w is 1 or -1 (Loom normalizes: warnings).
void DataCheck::reportUnit(const AccessorUse& use, size_t count, const AccessorStats& s) {
    std::string of = " of " + std::to_string(count) + " ";
    std::string what = use.semantic == "NORMAL" ? "normals" : "tangents";
    if (s.notUnit)
        mReport(DiagnosticCode::GltfNonUnit, true, use.pointer,
                std::to_string(s.notUnit) + of + what + " are not unit length");
    if (s.badSign)
        mReport(DiagnosticCode::GltfNonUnit, true, use.pointer,
                std::to_string(s.badSign) + of + "tangents have a w other than 1 or -1");
}

}  // namespace

void checkAccessorData(const Json& document, const tinygltf::Model& model,
                       const std::set<int>& lossy, Report& report) {
    DataCheck(document, model, lossy, report).run();
}

}  // namespace loom::gltf::validator
