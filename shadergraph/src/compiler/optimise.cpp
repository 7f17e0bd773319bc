// Optimising the compile graph: cancel transforms, fold constants, share identical nodes.
// One pass in topological order: each node's inputs are rewired first (to what a cancelled
// transform forwarded, to a folded constant, to the node it duplicates), then the node itself
// is tried for folding and sharing.
#include "compiler/optimise.h"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace loom::sg {
namespace {

using Vec = std::vector<double>;
using Inputs = std::map<std::string, Vec>;
using Fold =
    std::function<std::optional<Vec>(const Inputs&, const CompileNode&, const std::string&)>;

Vec fit(Vec v, int count) {
    if (count <= 0) return v;
    if (v.size() == 1 && count > 1) return Vec(static_cast<size_t>(count), v[0]);
    v.resize(static_cast<size_t>(count), 0.0);
    return v;
}

template <typename F>
Vec each(const Vec& a, F f) {
    Vec r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = f(a[i]);
    return r;
}

template <typename F>
Vec each(const Vec& a, const Vec& b, F f) {
    size_t n = std::max(a.size(), b.size());
    Vec x = fit(a, static_cast<int>(n)), y = fit(b, static_cast<int>(n)), r(n);
    for (size_t i = 0; i < n; ++i) r[i] = f(x[i], y[i]);
    return r;
}

template <typename F>
Vec each(const Vec& a, const Vec& b, const Vec& c, F f) {
    size_t n = std::max({a.size(), b.size(), c.size()});
    Vec x = fit(a, static_cast<int>(n)), y = fit(b, static_cast<int>(n)),
        z = fit(c, static_cast<int>(n)), r(n);
    for (size_t i = 0; i < n; ++i) r[i] = f(x[i], y[i], z[i]);
    return r;
}

double dot(const Vec& a, const Vec& b) {
    double sum = 0.0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) sum += a[i] * b[i];
    return sum;
}

Fold unary(std::function<double(double)> f) {
    return [f](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
        return each(in.at("In"), f);
    };
}

Fold binary(std::function<double(double, double)> f) {
    return [f](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
        return each(in.at("A"), in.at("B"), f);
    };
}

Fold same(const char* input) {
    return [input](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
        return in.at(input);
    };
}

Fold join(std::vector<const char*> inputs) {
    return
        [inputs](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
            Vec r;
            for (const char* name : inputs) r.push_back(in.at(name).at(0));
            return r;
        };
}

double glslMod(double a, double b) {
    return a - b * std::floor(a / b);
}

double smooth(double e0, double e1, double x) {
    double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// The math a node type computes, for constant inputs. Types not listed never fold.
const std::map<std::string, Fold>& foldTable() {
    static const std::map<std::string, Fold> table = {
        {"Value", same("Value")},
        {"Color", same("Color")},
        {"Vector 2", join({"X", "Y"})},
        {"Vector 3", join({"X", "Y", "Z"})},
        {"Vector 4", join({"X", "Y", "Z", "W"})},
        {"Add", binary([](double a, double b) { return a + b; })},
        {"Subtract", binary([](double a, double b) { return a - b; })},
        {"Multiply", binary([](double a, double b) { return a * b; })},
        {"Divide", binary([](double a, double b) { return a / b; })},
        {"Min", binary([](double a, double b) { return std::min(a, b); })},
        {"Max", binary([](double a, double b) { return std::max(a, b); })},
        {"Modulo", binary(glslMod)},
        {"Power", binary([](double a, double b) { return std::pow(a, b); })},
        {"Negate", unary([](double a) { return -a; })},
        {"One Minus", unary([](double a) { return 1.0 - a; })},
        {"Abs", unary([](double a) { return std::abs(a); })},
        {"Floor", unary([](double a) { return std::floor(a); })},
        {"Ceiling", unary([](double a) { return std::ceil(a); })},
        {"Fraction", unary([](double a) { return a - std::floor(a); })},
        {"Sign", unary([](double a) { return double((a > 0.0) - (a < 0.0)); })},
        {"Saturate", unary([](double a) { return std::clamp(a, 0.0, 1.0); })},
        {"Sqrt", unary([](double a) { return std::sqrt(a); })},
        {"Exp", unary([](double a) { return std::exp(a); })},
        {"Log", unary([](double a) { return std::log(a); })},
        {"Sin", unary([](double a) { return std::sin(a); })},
        {"Cos", unary([](double a) { return std::cos(a); })},
        {"Tan", unary([](double a) { return std::tan(a); })},
        {"Lerp",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return each(in.at("A"), in.at("B"), in.at("T"),
                         [](double a, double b, double t) { return a + (b - a) * t; });
         }},
        {"Clamp",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return each(
                 in.at("In"), in.at("Min"), in.at("Max"),
                 [](double x, double lo, double hi) { return std::min(std::max(x, lo), hi); });
         }},
        {"Step",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return each(in.at("Edge"), in.at("In"),
                         [](double e, double x) { return x < e ? 0.0 : 1.0; });
         }},
        {"Smoothstep",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return each(in.at("Edge 1"), in.at("Edge 2"), in.at("In"), smooth);
         }},
        {"Dot",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return Vec{dot(in.at("A"), in.at("B"))};
         }},
        {"Length",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             return Vec{std::sqrt(dot(in.at("In"), in.at("In")))};
         }},
        {"Distance",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             Vec d = each(in.at("A"), in.at("B"), [](double a, double b) { return a - b; });
             return Vec{std::sqrt(dot(d, d))};
         }},
        {"Normalize",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             double length = std::sqrt(dot(in.at("In"), in.at("In")));
             if (length == 0.0) return std::nullopt;
             return each(in.at("In"), [length](double a) { return a / length; });
         }},
        {"Cross",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             const Vec &a = in.at("A"), &b = in.at("B");
             if (a.size() != 3 || b.size() != 3) return std::nullopt;
             return Vec{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0]};
         }},
        {"Remap",
         [](const Inputs& in, const CompileNode&, const std::string&) -> std::optional<Vec> {
             Vec t = each(in.at("In"), in.at("From Min"), in.at("From Max"),
                          [](double x, double a, double b) { return (x - a) / (b - a); });
             return each(in.at("To Min"), in.at("To Max"), t,
                         [](double a, double b, double s) { return a + s * (b - a); });
         }},
        {"Swizzle",
         [](const Inputs& in, const CompileNode& node, const std::string&) -> std::optional<Vec> {
             auto it = node.settings.find("Mask");
             auto* mask =
                 it == node.settings.end() ? nullptr : std::get_if<std::string>(&it->second);
             if (!mask) return std::nullopt;
             static const std::string kXyzw = "xyzw", kRgba = "rgba";
             const Vec& v = in.at("In");
             Vec r;
             for (char c : *mask) {
                 size_t i = kXyzw.find(c);
                 if (i == std::string::npos) i = kRgba.find(c);
                 if (i == std::string::npos || i >= v.size()) return std::nullopt;
                 r.push_back(v[i]);
             }
             return r;
         }},
        {"Split",
         [](const Inputs& in, const CompileNode&, const std::string& out) -> std::optional<Vec> {
             static const std::string kNames = "RGBA";
             Vec v = in.at("In");
             v.resize(4, 0.0);
             size_t i = kNames.find(out);
             if (out.size() != 1 || i == std::string::npos) return std::nullopt;
             return Vec{v[i]};
         }},
        {"Combine",
         [](const Inputs& in, const CompileNode&, const std::string& out) -> std::optional<Vec> {
             Vec all = {in.at("R")[0], in.at("G")[0], in.at("B")[0], in.at("A")[0]};
             size_t n = out == "RGBA" ? 4 : out == "RG" ? 2 : 3;
             all.resize(n);
             return all;
         }},
    };
    return table;
}

std::optional<Vec> literal(const CompileInput& in) {
    if (in.source >= 0 || !in.binding.empty() || in.published) return std::nullopt;
    if (auto* d = std::get_if<double>(&in.value)) return Vec{*d};
    if (auto* v = std::get_if<std::vector<double>>(&in.value)) return *v;
    return std::nullopt;
}

// What makes two nodes compute the same: the code and every input.
std::string nodeKey(const CompileNode& node) {
    std::ostringstream key;
    key << node.type << '\x1f' << int(node.origin) << '\x1f' << int(node.stage) << '\x1f'
        << node.glsl << '\x1f';
    for (const auto& [name, value] : node.settings) key << name << '=' << formatValue(value) << ';';
    for (const auto& in : node.inputs) {
        key << '\x1e' << in.name << ':' << typeName(in.type) << ':' << in.source << ':'
            << in.sourceSlot << ':' << in.broadcast << ':' << formatValue(in.value) << ':'
            << in.binding << ':' << in.property;
    }
    for (const auto& out : node.outputs) key << '\x1d' << out.name << ':' << typeName(out.type);
    return key.str();
}

const Value* setting(const CompileNode& node, const char* name) {
    auto it = node.settings.find(name);
    return it == node.settings.end() ? nullptr : &it->second;
}

// Transform(B -> A) of Transform(A -> B) of the same kind of vector gives back the input.
bool cancels(const CompileNode& outer, const CompileNode& inner) {
    if (outer.type != "Transform" || inner.type != "Transform") return false;
    const Value *from = setting(outer, "From"), *to = setting(outer, "To");
    const Value *innerFrom = setting(inner, "From"), *innerTo = setting(inner, "To");
    const Value *kind = setting(outer, "Kind"), *innerKind = setting(inner, "Kind");
    if (!from || !to || !innerFrom || !innerTo) return false;
    bool sameKind = (kind && innerKind) ? *kind == *innerKind : kind == innerKind;
    return sameKind && *from == *innerTo && *to == *innerFrom;
}

}  // namespace

std::optional<std::vector<double>> foldOutput(const CompileNode& node, const std::string& output) {
    if (node.origin == NodeOrigin::Transform) return std::nullopt;
    const auto& table = foldTable();
    auto fold = table.find(node.type);
    if (fold == table.end()) return std::nullopt;
    Inputs inputs;
    for (const auto& in : node.inputs) {
        if (componentCount(in.type) == 0 || componentCount(in.type) > 4) return std::nullopt;
        std::optional<Vec> value = literal(in);
        if (!value) return std::nullopt;
        inputs[in.name] = fit(*value, componentCount(in.type));
    }
    for (const auto& out : node.outputs) {
        if (out.name != output) continue;
        if (componentCount(out.type) == 0 || componentCount(out.type) > 4) return std::nullopt;
        std::optional<Vec> result;
        try {
            result = fold->second(inputs, node, output);
        } catch (const std::out_of_range&) {
            return std::nullopt;  // an input the table reads is missing
        }
        if (!result) return std::nullopt;
        for (double v : *result) {
            if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude) return std::nullopt;
        }
        return fit(*result, componentCount(out.type));
    }
    return std::nullopt;
}

OptimiseReport optimise(CompileGraph& graph) {
    OptimiseReport report;
    std::map<std::pair<int, std::string>, CompileInput> replaced;  // (node, output) -> input
    std::map<std::string, int> seen;
    std::vector<int> alias(graph.nodes.size(), -1);
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        CompileNode& node = graph.nodes[i];
        for (CompileInput& in : node.inputs) {
            if (in.source < 0) continue;
            if (alias[static_cast<size_t>(in.source)] >= 0)
                in.source = alias[static_cast<size_t>(in.source)];
            auto it = replaced.find({in.source, in.sourceSlot});
            if (it == replaced.end()) continue;
            CompileInput with = it->second;
            with.name = in.name;
            with.type = in.type;
            with.normalized = in.normalized;
            with.broadcast = in.broadcast || with.broadcast;
            if (with.source < 0) with.broadcast = false;  // literals are fitted to the type
            in = with;
        }
        if (static_cast<int>(i) == graph.root) continue;
        // Cancelling transforms.
        if (node.type == "Transform" && node.inputs.size() == 1 && node.inputs[0].source >= 0) {
            const CompileNode& inner = graph.nodes[static_cast<size_t>(node.inputs[0].source)];
            if (cancels(node, inner) && !inner.inputs.empty()) {
                replaced[{static_cast<int>(i), "Out"}] = inner.inputs[0];
                ++report.cancelledTransforms;
                continue;
            }
        }
        // Folding.
        bool folded = !node.outputs.empty();
        std::vector<std::pair<std::string, Vec>> values;
        for (const auto& out : node.outputs) {
            std::optional<Vec> value = foldOutput(node, out.name);
            if (!value) {
                folded = false;
                break;
            }
            values.push_back({out.name, *value});
        }
        if (folded) {
            for (auto& [name, value] : values) {
                CompileInput constant;
                constant.value = value.size() == 1 ? Value(value[0]) : Value(value);
                replaced[{static_cast<int>(i), name}] = constant;
            }
            ++report.foldedNodes;
            continue;
        }
        // Sharing.
        auto [it, inserted] = seen.try_emplace(nodeKey(node), static_cast<int>(i));
        if (!inserted) {
            alias[i] = it->second;
            ++report.sharedNodes;
        }
    }
    return report;
}

}  // namespace loom::sg
