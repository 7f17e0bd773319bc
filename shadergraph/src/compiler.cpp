// The shader graph compiler: compile graph -> passes of values -> stage placement ->
// interpolator packing -> effect file text with a source map (compiler.h has the phases).
#include "shadergraph/compiler.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "optimise.h"
#include "snippets.h"

namespace loom::sg {

NodeId SourceMap::nodeAt(int line) const {
    if (line < 1 || line > static_cast<int>(lines.size())) return kNoNode;
    return lines[static_cast<size_t>(line - 1)];
}

namespace {

// [SECTION] GLSL text helpers
std::string number(double v) {
    if (v == std::floor(v) && std::abs(v) < 1e7) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.1f", v);
        return buffer;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    std::string text = buffer;
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

// A literal of `type` from a value (numbers spread or padded to fit).
std::string literalFor(const Value& value, SlotType type) {
    int count = componentCount(type);
    std::vector<double> numbers;
    if (auto* d = std::get_if<double>(&value)) numbers = {*d};
    if (auto* b = std::get_if<bool>(&value)) numbers = {*b ? 1.0 : 0.0};
    if (auto* v = std::get_if<std::vector<double>>(&value)) numbers = *v;
    if (numbers.empty()) numbers = {0.0};
    if (type == SlotType::Int) return std::to_string(static_cast<long long>(numbers[0]));
    if (count <= 1) return number(numbers[0]);
    bool same = std::all_of(numbers.begin(), numbers.end(),
                            [&](double n) { return n == numbers[0]; });
    std::string glsl(glslTypeName(type));
    if (same || numbers.size() == 1) return glsl + "(" + number(numbers[0]) + ")";
    numbers.resize(static_cast<size_t>(count), 0.0);
    std::string text = glsl + "(";
    for (size_t i = 0; i < numbers.size(); ++i) text += (i ? ", " : "") + number(numbers[i]);
    return text + ")";
}

bool isZero(const Value& value) {
    if (auto* d = std::get_if<double>(&value)) return *d == 0.0;
    if (auto* v = std::get_if<std::vector<double>>(&value)) {
        return std::all_of(v->begin(), v->end(), [](double n) { return n == 0.0; });
    }
    return std::holds_alternative<std::monostate>(value);
}

std::string identifier(std::string_view text) {
    std::string id;
    for (char c : text) {
        if (std::isalnum(static_cast<unsigned char>(c))) {
            id += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        } else if (!id.empty() && id.back() != '_') {
            id += '_';
        }
    }
    while (!id.empty() && id.back() == '_') id.pop_back();
    if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "v" + id;
    return id;
}

// "$name" references replaced by `replace(name)`.
std::string replaceBuiltins(const std::string& text,
                            const std::function<std::string(const std::string&)>& replace) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '$') {
            out += text[i];
            continue;
        }
        size_t end = i + 1;
        while (end < text.size() &&
               (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) {
            ++end;
        }
        out += replace(text.substr(i + 1, end - i - 1));
        i = end - 1;
    }
    return out;
}

// "{Out} = expression;" alone: the expression, so it can become one declaration.
std::optional<std::string> singleAssignment(const std::string& snippet, const std::string& out) {
    std::string head = "{" + out + "} = ";
    std::string text = snippet;
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    if (text.rfind(head, 0) != 0 || text.back() != ';') return std::nullopt;
    std::string expression = text.substr(head.size(), text.size() - head.size() - 1);
    if (expression.find(';') != std::string::npos || expression.find('{' + out + '}') != std::string::npos) {
        return std::nullopt;
    }
    return expression;
}

std::vector<std::string> splitLines(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream stream(text);
    std::string line;
    while (std::getline(stream, line)) lines.push_back(line);
    return lines;
}

bool readsAttributes(const std::string& glsl) {
    for (const char* attribute : {"loom_Position", "loom_Normal", "loom_Tangent", "loom_UV0", "loom_UV1"}) {
        if (glsl.find(attribute) != std::string::npos) return true;
    }
    return false;
}

// Vectors, and matrices (a mat3 crosses as three vec3 columns, each interpolating linearly).
bool interpolates(SlotType type) {
    int n = componentCount(type);
    return (n >= 1 && n <= 4 && type != SlotType::Int) || type == SlotType::Mat3 ||
           type == SlotType::Mat4;
}

bool isMatrix(SlotType type) {
    return type == SlotType::Mat3 || type == SlotType::Mat4;
}

std::string_view swizzleFor(int offset, int count) {
    static const std::string kLetters = "xyzw";
    return std::string_view(kLetters).substr(static_cast<size_t>(offset), static_cast<size_t>(count));
}

std::string_view vectorType(int count) {
    static const char* kTypes[] = {"float", "float", "vec2", "vec3", "vec4"};
    return kTypes[std::clamp(count, 0, 4)];
}

// [SECTION] Uniforms: material properties and textures
struct TextureUniform {
    std::string name;
    SlotType type = SlotType::Texture2D;
    std::string defaultName = "white";  // what the effect file says
    std::string path;                   // a file, given to the material as its value
    bool linear = false;
    std::string displayName;
    bool published = false;  // a published slot's property; else one per distinct texture
};

struct Properties {
    std::vector<MaterialProperty> published;
    std::map<std::string, const MaterialProperty*> byName;
    std::vector<TextureUniform> textures;
    std::set<std::string> names;

    std::string texture(SlotType type, const std::string& value, bool linear, const std::string& owner,
                        const std::string& publishedName) {
        static const std::set<std::string> kNames = {"white", "black", "gray", "grey", "bump"};
        bool named = kNames.count(value) > 0;
        for (const auto& t : textures) {
            if (!publishedName.empty() && t.name == publishedName) return t.name;
            if (publishedName.empty() && !t.published && t.type == type &&
                (named ? t.defaultName == value && t.path.empty() : t.path == value) &&
                t.linear == linear) {
                return t.name;
            }
        }
        TextureUniform t;
        t.type = type;
        t.linear = linear;
        if (named) {
            t.defaultName = value == "grey" ? "gray" : value;
        } else {
            t.defaultName = type == SlotType::Cube ? "black" : linear ? "bump" : "white";
            t.path = value;
        }
        t.published = !publishedName.empty();
        if (t.published) {
            t.name = publishedName;
            t.displayName = byName.count(publishedName) ? byName.at(publishedName)->displayName : "";
        } else {
            t.displayName = owner;
            std::string base = "_";
            bool upper = true;
            for (char c : owner) {
                if (!std::isalnum(static_cast<unsigned char>(c))) {
                    upper = true;
                    continue;
                }
                base += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
                upper = false;
            }
            t.name = base;
            for (int n = 2; names.count(t.name); ++n) t.name = base + std::to_string(n);
        }
        names.insert(t.name);
        textures.push_back(t);
        return t.name;
    }
};

// [SECTION] A pass: the values it computes
enum class Mode { Base, Light, ShadowCaster };

struct Variable {
    std::string name;
    SlotType type = SlotType::Float;
    bool normalized = false;
};

struct Op {
    int node = -1;  // compile node index; -1 for a built-in value
    const BuiltinValue* builtin = nullptr;
    NodeId id = kNoNode;
    std::vector<std::string> code;  // statements, placeholders expanded
    std::string functions;
    std::vector<Variable> variables;
    std::vector<int> deps;          // ops read (with repeats: one per reading input)
    std::set<std::string> uniforms;
    std::vector<std::string> keywords;
    bool linear = false;
    bool additive = false;          // linear in all inputs together
    bool attributes = false;        // reads vertex attributes: the vertex stage computes it
    bool fragmentOnly = false;      // samples textures, or reads a fragment-only value
    Stage forced = Stage::Either;
    bool light = false;             // reads the light being drawn
    // Placement.
    bool canVertex = true;        // nothing it reads (at any depth) exists only per fragment
    Stage stage = Stage::Either;  // Vertex: per vertex, interpolated; Either: uniform
    bool inVertex = false, inFragment = false, interpolated = false;
    bool renormalize = false;  // interpolated unit vector that a fragment reader wants unit
    // Keyword guards: the op is emitted only `#if defined(guard)` in that stage ("" always).
    std::string vertexGuard, fragmentGuard;
};

struct PassOutputs {
    std::string color, alpha, emission;  // GLSL expressions; empty: none
};

class PassBuilder {
public:
    PassBuilder(const CompileGraph& graph, const std::vector<std::set<std::string>>& used,
                Mode mode, Properties& properties)
        : mGraph(graph), mUsed(used), mMode(mode), mProperties(properties) {}

    std::vector<Op> ops;

    // The GLSL expression of an input of compile node `node` (registering what it reads).
    std::string input(const CompileNode& node, const CompileInput& in, std::vector<int>& deps,
                      std::set<std::string>& uniforms) {
        std::string glslType(glslTypeName(in.type));
        if (in.source >= 0) {
            int op = nodeOp(in.source, in.sourceSlot);
            deps.push_back(op);
            std::string variable = variableOf(in.source, in.sourceSlot);
            return in.broadcast ? glslType + "(" + variable + ")" : variable;
        }
        if (in.type == SlotType::Texture2D || in.type == SlotType::Cube) {
            auto* text = std::get_if<std::string>(&in.value);
            std::string name = mProperties.texture(in.type, text ? *text : "white",
                                                   node.type == "Normal Map", node.type,
                                                   in.published ? in.property : "");
            uniforms.insert(name);
            return name;
        }
        if (in.published) {
            uniforms.insert(in.property);
            switch (in.type) {
                case SlotType::Color:
                    return in.property + ".rgb";
                case SlotType::Vec2:
                    return in.property + ".xy";
                case SlotType::Vec3:
                    return in.property + ".xyz";
                default:
                    return in.property;
            }
        }
        if (!in.binding.empty()) {
            int op = builtinOp(in.binding.substr(1));
            if (op < 0) return literalFor(Value{}, in.type);
            deps.push_back(op);
            return ops[static_cast<size_t>(op)].variables[0].name;
        }
        return literalFor(in.value, in.type);
    }

    // The op computing `output` of compile node `index`. A node whose outputs are independent
    // expressions (Light, Split, Time) gets one op per output, so each is placed on its own:
    // the Light node's direction can go per vertex while its attenuation stays per fragment.
    int nodeOp(int index, const std::string& output) {
        const CompileNode& node = mGraph.nodes[static_cast<size_t>(index)];
        bool expressions = node.definition && node.definition->glsl.empty() && !node.definition->emit &&
                           node.origin == NodeOrigin::User;
        std::pair<int, std::string> key{index, expressions ? output : std::string()};
        if (auto it = mNodeOps.find(key); it != mNodeOps.end()) return it->second;
        Op op;
        op.node = index;
        op.id = node.id;
        op.forced = node.stage;
        op.fragmentOnly = node.definition && node.definition->stage == Stage::Fragment;
        if (node.definition && node.definition->stage == Stage::Vertex) op.forced = Stage::Vertex;
        op.linear = node.origin == NodeOrigin::Transform ||
                    (node.definition && node.definition->linear);
        if (node.origin == NodeOrigin::Normalize) op.linear = false;
        op.additive = op.linear && node.definition && node.definition->additive;
        bool base = mMode != Mode::Light;
        op.light = node.definition && node.definition->light && !base;
        std::set<std::string> used = mUsed[static_cast<size_t>(index)];
        if (expressions) used = {output};

        std::vector<PortDefinition> inPorts, outPorts;
        if (node.definition) node.definition->portsFor(node.settings, inPorts, outPorts);
        std::string snippet = node.glsl;
        if (node.origin == NodeOrigin::User && node.definition && base && !node.definition->baseGlsl.empty()) {
            snippet = node.definition->glslFor(node.settings, true);
        }
        if (node.definition && node.origin == NodeOrigin::User) {
            op.functions = node.definition->functionsFor(node.settings);
        }
        // Outputs this op declares.
        for (const auto& out : node.outputs) {
            if (expressions && !used.count(out.name)) continue;
            op.variables.push_back({variableName(index, out.name), out.type, out.normalized});
        }
        auto expand = [&](const std::string& text) {
            std::string result;
            size_t at = 0;
            for (const Placeholder& p : placeholders(text)) {
                result += text.substr(at, p.begin - at);
                at = p.end;
                const CompileInput* in = findInput(node, p.name);
                const CompileOutput* out = findOutput(node, p.name);
                if (p.typeOf) {
                    result += in ? std::string(glslTypeName(in->type))
                                 : out ? std::string(glslTypeName(out->type)) : "float";
                } else if (in) {
                    result += input(node, *in, op.deps, op.uniforms);
                } else if (out) {
                    result += variableName(index, out->name);
                } else {
                    result += text.substr(p.begin, p.end - p.begin);  // reported by the compile graph
                }
            }
            result += text.substr(at);
            return replaceBuiltins(result, [&](const std::string& name) {
                int dep = builtinOp(name);
                if (dep < 0) return "$" + name;
                op.deps.push_back(dep);
                return ops[static_cast<size_t>(dep)].variables[0].name;
            });
        };
        if (expressions) {
            for (const auto& port : outPorts) {
                if (!used.count(port.name)) continue;
                const CompileOutput* out = findOutput(node, port.name);
                if (!out) continue;
                std::string expression = expand(substituteSettings(port.expression, node.settings));
                op.code.push_back(std::string(glslTypeName(out->type)) + " " +
                                  variableName(index, out->name) + " = " + expression + ";");
            }
        } else if (node.outputs.size() == 1 && singleAssignment(snippet, node.outputs[0].name)) {
            const CompileOutput& out = node.outputs[0];
            std::string expression = expand(*singleAssignment(snippet, out.name));
            op.code.push_back(std::string(glslTypeName(out.type)) + " " +
                              variableName(index, out.name) + " = " + expression + ";");
        } else {
            for (const auto& out : node.outputs) {
                op.code.push_back(std::string(glslTypeName(out.type)) + " " +
                                  variableName(index, out.name) + ";");
            }
            op.code.push_back("{");
            for (const auto& line : splitLines(expand(snippet))) op.code.push_back("    " + line);
            op.code.push_back("}");
        }
        int at = static_cast<int>(ops.size());
        ops.push_back(std::move(op));
        mNodeOps[key] = at;
        return at;
    }

    // After moveVertices(), the surface is where Vertex Position put it: the world position,
    // and every built-in computed from it (light and view directions, attenuation, the shadow
    // lookup), are the moved ones. What Vertex Position itself reads stays the mesh's.
    int moveVertices(int positionOp, const std::string& position) {
        Op op;
        op.variables.push_back({"movedWorldPosition", SlotType::Vec3, false});
        op.code.push_back("vec3 movedWorldPosition = loom_objectToWorld(" + position + ");");
        op.linear = true;
        if (positionOp >= 0) op.deps.push_back(positionOp);
        op.attributes = positionOp < 0;  // a constant position: still one per vertex
        mMoved = static_cast<int>(ops.size());
        ops.push_back(std::move(op));
        return mMoved;
    }

    bool readsWorldPosition(const std::string& name) const {
        if (name == "worldPosition") return true;
        const BuiltinValue* builtin = findBuiltin(name);
        if (!builtin) return false;
        for (const auto& ref : builtinReferences(builtin->glsl + " " + builtin->baseGlsl)) {
            if (readsWorldPosition(ref)) return true;
        }
        return false;
    }

    int builtinOp(const std::string& name) {
        bool moved = mMoved >= 0 && readsWorldPosition(name);
        if (moved && name == "worldPosition") return mMoved;
        std::string key = moved ? "moved:" + name : name;
        if (auto it = mBuiltinOps.find(key); it != mBuiltinOps.end()) return it->second;
        const BuiltinValue* builtin = findBuiltin(name);
        if (!builtin) return -1;
        std::string variable = moved ? "moved" + std::string(1, static_cast<char>(std::toupper(
                                                              static_cast<unsigned char>(name[0])))) +
                                           name.substr(1)
                                     : name;
        Op op;
        op.builtin = builtin;
        bool base = mMode != Mode::Light;
        std::string glsl = builtin->light && base ? builtin->baseGlsl : builtin->glsl;
        op.light = builtin->light && !base;
        op.linear = builtin->linear;
        op.attributes = readsAttributes(glsl);
        op.fragmentOnly = builtin->stage == Stage::Fragment && !(builtin->light && base);
        if (!(builtin->light && base)) op.keywords = builtin->keywords;
        std::string expression = replaceBuiltins(glsl, [&](const std::string& ref) {
            int dep = builtinOp(ref);
            if (dep < 0) return "$" + ref;
            op.deps.push_back(dep);
            return ops[static_cast<size_t>(dep)].variables[0].name;
        });
        op.variables.push_back({variable, builtin->type, builtin->normalized});
        std::string declaration = std::string(glslTypeName(builtin->type)) + " " + variable + " = ";
        if (!builtin->guard.empty() && !(builtin->light && base)) {
            op.code = {"#if defined(" + builtin->guard + ")", declaration + expression + ";", "#else",
                       declaration + builtin->baseGlsl + ";", "#endif"};
        } else {
            op.code.push_back(declaration + expression + ";");
        }
        int at = static_cast<int>(ops.size());
        ops.push_back(std::move(op));
        mBuiltinOps[key] = at;
        return at;
    }

    std::string variableOf(int node, const std::string& slot) const {
        return variableName(node, slot);
    }

    static bool interpolable(const Op& op) {
        return std::all_of(op.variables.begin(), op.variables.end(),
                           [](const Variable& v) { return interpolates(v.type); });
    }

private:
    std::string variableName(int index, const std::string& slot) const {
        const CompileNode& node = mGraph.nodes[static_cast<size_t>(index)];
        std::string base = identifier(node.origin == NodeOrigin::User ? node.type
                                      : node.origin == NodeOrigin::Transform ? "transform"
                                                                             : "normalize");
        std::string name = base + "_" + std::to_string(node.id);
        if (node.origin != NodeOrigin::User) name += "_" + std::to_string(index);
        if (node.outputs.size() > 1) name += "_" + identifier(slot);
        return name;
    }

    static const CompileInput* findInput(const CompileNode& node, const std::string& name) {
        for (const auto& in : node.inputs) {
            if (in.name == name) return &in;
        }
        return nullptr;
    }
    static const CompileOutput* findOutput(const CompileNode& node, const std::string& name) {
        for (const auto& out : node.outputs) {
            if (out.name == name) return &out;
        }
        return nullptr;
    }

    const CompileGraph& mGraph;
    const std::vector<std::set<std::string>>& mUsed;
    Mode mMode;
    Properties& mProperties;
    std::map<std::pair<int, std::string>, int> mNodeOps;
    std::map<std::string, int> mBuiltinOps;
    int mMoved = -1;  // the moved world position's op, after moveVertices()
};

// [SECTION] Which outputs of which nodes a pass reads
// Walks from the root's inputs through each node's snippet for the pass, so nodes that only
// a lighting node's Light-pass code reads are absent from the Base pass.
std::vector<std::set<std::string>> usedOutputs(const CompileGraph& graph,
                                               const std::vector<std::string>& rootInputs,
                                               const std::string& rootOutput, Mode mode) {
    std::vector<std::set<std::string>> used(graph.nodes.size());
    std::vector<char> reached(graph.nodes.size(), 0);
    const CompileNode& root = graph.nodes[static_cast<size_t>(graph.root)];
    auto readInput = [&](const CompileInput& in) {
        if (in.source < 0) return;
        used[static_cast<size_t>(in.source)].insert(in.sourceSlot);
        reached[static_cast<size_t>(in.source)] = 1;
    };
    if (!rootOutput.empty()) {
        used[static_cast<size_t>(graph.root)].insert(rootOutput);
        reached[static_cast<size_t>(graph.root)] = 1;
    } else {
        for (const auto& in : root.inputs) {
            if (std::find(rootInputs.begin(), rootInputs.end(), in.name) != rootInputs.end()) readInput(in);
        }
    }
    bool base = mode != Mode::Light;
    for (int i = static_cast<int>(graph.nodes.size()) - 1; i >= 0; --i) {
        if (!reached[static_cast<size_t>(i)] || (i == graph.root && rootOutput.empty())) continue;
        const CompileNode& node = graph.nodes[static_cast<size_t>(i)];
        std::string text = node.glsl;
        if (node.definition && node.origin == NodeOrigin::User) {
            if (base && !node.definition->baseGlsl.empty()) {
                text = node.definition->glslFor(node.settings, true);
            } else if (node.definition->glsl.empty() && !node.definition->emit) {
                std::vector<PortDefinition> in, out;
                node.definition->portsFor(node.settings, in, out);
                text.clear();
                for (const auto& port : out) {
                    if (used[static_cast<size_t>(i)].count(port.name)) {
                        text += substituteSettings(port.expression, node.settings) + "\n";
                    }
                }
            }
        }
        std::set<std::string> named;
        for (const auto& p : placeholders(text)) {
            if (!p.typeOf) named.insert(p.name);
        }
        for (const auto& in : node.inputs) {
            if (named.count(in.name)) readInput(in);
        }
    }
    return used;
}

// [SECTION] Placement
void place(std::vector<Op>& ops, Placement placement, Diagnostics& diagnostics) {
    for (Op& op : ops) {
        bool fragmentInput = false;
        int varying = 0;
        op.canVertex = !op.fragmentOnly;
        for (int dep : op.deps) {
            const Op& d = ops[static_cast<size_t>(dep)];
            if (d.stage == Stage::Fragment) fragmentInput = true;
            if (d.stage == Stage::Vertex) ++varying;
            op.canVertex = op.canVertex && d.canVertex;
        }
        if (op.attributes) {
            op.stage = Stage::Vertex;
        } else if (op.forced == Stage::Vertex && op.canVertex) {
            // What it reads is computed per vertex for it (schedule()), even where that is not
            // exact: the thesis's per-vertex lighting, on request.
            op.stage = Stage::Vertex;
        } else if (placement == Placement::Thesis && op.canVertex && op.forced != Stage::Fragment &&
                   (varying > 0 || fragmentInput) && PassBuilder::interpolable(op)) {
            op.stage = Stage::Vertex;
        } else if (op.fragmentOnly || fragmentInput) {
            op.stage = Stage::Fragment;
            if (op.forced == Stage::Vertex && op.node >= 0) {
                diagnostics.push_back(
                    {Code::StageConflict, Severity::Warning, op.id, {},
                     op.fragmentOnly ? "this node samples a texture or reads the light's "
                                       "attenuation or shadow, which exist only per fragment: it "
                                       "stays in the fragment stage"
                                     : "this node reads values computed per fragment: it stays "
                                       "in the fragment stage"});
            }
        } else if (!PassBuilder::interpolable(op)) {
            // A value that cannot cross (an int): computed per vertex for vertex readers, and
            // again from what it reads for fragment readers (schedule()).
            op.stage = op.forced == Stage::Fragment ? Stage::Fragment
                       : varying                    ? Stage::Vertex
                                                    : Stage::Either;
        } else if (op.forced != Stage::Either) {
            op.stage = op.forced;
        } else if (varying == 0) {
            op.stage = Stage::Either;
        } else if (placement == Placement::Thesis) {
            op.stage = Stage::Vertex;
        } else if (op.builtin) {
            op.stage = op.linear ? Stage::Vertex : Stage::Fragment;
        } else {
            op.stage = op.linear && (varying == 1 || op.additive) ? Stage::Vertex : Stage::Fragment;
        }
    }
}

// [SECTION] Interpolator packing (thesis fig. 5.5): first fit, largest first, so values
// share a vec4 where they fit; a value never spans two slots. Matrices cross as they are
// (loom_m0, one slot per column) after the packed vectors (loom_v0 ...).
struct Interpolant {
    std::string variable;
    SlotType type;
    bool normalized;
    int slot = 0, offset = 0;
    NodeId node;
    std::string guard;  // written and read only with this keyword ("" always)
};

// Returns the vec4 slots the vectors use; matrices get `slot` = their index among matrices.
int pack(std::vector<Interpolant>& values) {
    std::vector<size_t> order;
    int matrices = 0;
    for (size_t i = 0; i < values.size(); ++i) {
        if (isMatrix(values[i].type)) {
            values[i].slot = matrices++;
        } else {
            order.push_back(i);
        }
    }
    // Values under a keyword get slots of their own, after the others: a slot is declared
    // under one keyword or none.
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        if (values[a].guard != values[b].guard) return values[a].guard < values[b].guard;
        return componentCount(values[a].type) > componentCount(values[b].type);
    });
    std::vector<int> fill;
    std::vector<std::string> guards;
    for (size_t i : order) {
        int n = componentCount(values[i].type);
        size_t slot = 0;
        while (slot < fill.size() && (fill[slot] + n > 4 || guards[slot] != values[i].guard)) ++slot;
        if (slot == fill.size()) guards.push_back(values[i].guard);
        if (slot == fill.size()) fill.push_back(0);
        values[i].slot = static_cast<int>(slot);
        values[i].offset = fill[slot];
        fill[slot] += n;
    }
    return static_cast<int>(fill.size());
}

// [SECTION] Writing the effect file
class Writer {
public:
    void line(const std::string& text, NodeId node = kNoNode) {
        mText += text + "\n";
        mMap.lines.push_back(node);
    }
    std::string text() const { return mText; }
    SourceMap map() const { return mMap; }

private:
    std::string mText;
    SourceMap mMap;
};

const char* kIndent = "            ";

struct RenderState {
    std::string blend = "opaque", cull = "back", queue = "geometry";
    bool depthWrite = true;
};

RenderState renderState(const CompileNode& output) {
    RenderState state;
    auto text = [&](const char* name, std::string& into) {
        auto it = output.settings.find(name);
        if (it == output.settings.end()) return;
        if (auto* s = std::get_if<std::string>(&it->second)) into = *s;
    };
    text("Blend", state.blend);
    text("Cull", state.cull);
    text("Queue", state.queue);
    if (auto it = output.settings.find("Depth Write"); it != output.settings.end()) {
        if (auto* b = std::get_if<bool>(&it->second)) state.depthWrite = *b;
    }
    return state;
}

std::string queueTag(const std::string& queue) {
    static const std::map<std::string, std::string> kTags = {
        {"background", "Background"}, {"geometry", "Geometry"}, {"alphatest", "AlphaTest"},
        {"transparent", "Transparent"}, {"overlay", "Overlay"}};
    auto it = kTags.find(queue);
    return it == kTags.end() ? "Geometry" : it->second;
}

std::string capitalised(std::string text) {
    if (!text.empty()) text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    return text;
}


struct BuiltPass {
    Mode mode = Mode::Base;
    std::vector<Op> ops;
    PassOutputs outputs;
    std::string worldPosition;  // the variable gl_Position is made from, when not displaced
    std::set<std::string> uniforms;
    std::vector<Interpolant> interpolants;
    int slots = 0;        // all the vec4 slots, matrices' columns included
    int vectorSlots = 0;  // loom_v0 ...
};

const char* passName(Mode mode) {
    return mode == Mode::Base ? "BASE" : mode == Mode::Light ? "LIGHT" : "SHADOWCASTER";
}
const char* lightModeName(Mode mode) {
    return mode == Mode::Base ? "Base" : mode == Mode::Light ? "Light" : "ShadowCaster";
}

std::string declarationOf(const std::string& name, const Properties& properties) {
    for (const auto& t : properties.textures) {
        if (t.name == name) {
            return std::string("uniform ") +
                   (t.type == SlotType::Cube ? "samplerCube " : "sampler2D ") + name + ";";
        }
    }
    auto it = properties.byName.find(name);
    if (it != properties.byName.end() &&
        (it->second->kind == PropertyKind::Float || it->second->kind == PropertyKind::Range)) {
        return "uniform float " + name + ";";
    }
    return "uniform vec4 " + name + ";";
}

class Compiler {
public:
    Compiler(const Graph& graph, const NodeLibrary& library, const CompilerOptions& options)
        : mGraph(graph), mLibrary(library), mOptions(options) {}

    CompiledEffect run() {
        CompileOptions compileOptions;
        compileOptions.root = mOptions.preview;
        mCompiled = buildCompileGraph(mGraph, mLibrary, compileOptions);
        mResult.diagnostics = mCompiled.diagnostics;
        if (mCompiled.root < 0 || hasErrors(mCompiled.diagnostics)) return std::move(mResult);
        optimise(mCompiled);
        mProperties.published = materialProperties(mGraph);
        for (const auto& p : mProperties.published) mProperties.names.insert(p.name);
        for (const auto& p : mProperties.published) mProperties.byName[p.name] = &p;
        if (!preview()) mState = renderState(root());
        if (preview() && !choosePreviewOutput()) return std::move(mResult);

        std::vector<BuiltPass> passes;
        passes.push_back(build(Mode::Base));
        if (lit()) passes.push_back(build(Mode::Light));
        if (displaced()) passes.push_back(build(Mode::ShadowCaster));
        if (hasErrors(mResult.diagnostics)) return std::move(mResult);

        Writer writer;
        write(writer, passes);
        mResult.text = writer.text();
        mResult.sourceMap = writer.map();
        mResult.properties = mProperties.published;
        describe(passes);
        return std::move(mResult);
    }

private:
    bool preview() const { return mOptions.preview != kNoNode; }
    const CompileNode& root() const { return mCompiled.nodes[static_cast<size_t>(mCompiled.root)]; }

    bool choosePreviewOutput() {
        if (root().outputs.empty()) {
            mResult.diagnostics.push_back({Code::NoOutput, Severity::Error, root().id, {},
                                           root().type + " has no output to preview"});
            return false;
        }
        mPreviewOutput = root().outputs[0].name;
        for (const auto& out : root().outputs) {
            if (out.type == SlotType::Color) {
                mPreviewOutput = out.name;
                break;
            }
        }
        return true;
    }

    std::vector<std::string> rootInputs(Mode mode) const {
        if (mode == Mode::ShadowCaster) return {"Vertex Position"};
        std::vector<std::string> inputs = {"Color", "Vertex Position"};
        if (mode == Mode::Base) inputs.push_back("Emission");
        if (mState.blend == "alpha") inputs.push_back("Alpha");
        return inputs;
    }

    // Whether what Color shows depends on the light: then a Light pass draws it per light.
    bool lit() {
        std::vector<std::set<std::string>> used =
            usedOutputs(mCompiled, {"Color"}, mPreviewOutput, Mode::Light);
        Properties properties = mProperties;
        PassBuilder probe(mCompiled, used, Mode::Light, properties);
        if (preview()) {
            probe.nodeOp(mCompiled.root, mPreviewOutput);
        } else {
            std::vector<int> deps;
            std::set<std::string> uniforms;
            for (const CompileInput& in : root().inputs) {
                if (in.name == "Color") probe.input(root(), in, deps, uniforms);
            }
        }
        return std::any_of(probe.ops.begin(), probe.ops.end(), [](const Op& op) { return op.light; });
    }

    bool displaced() const {
        if (preview()) return false;
        for (const auto& in : root().inputs) {
            if (in.name == "Vertex Position" && (in.source >= 0 || in.published)) return true;
        }
        return false;
    }

    BuiltPass build(Mode mode) {
        BuiltPass b;
        b.mode = mode;
        std::vector<std::string> inputs = rootInputs(mode);
        std::vector<std::set<std::string>> used =
            usedOutputs(mCompiled, inputs, mPreviewOutput, mode);
        PassBuilder pass(mCompiled, used, mode, mProperties);
        std::vector<int> fragmentRoots, vertexRoots;
        if (preview()) {
            int op = pass.nodeOp(mCompiled.root, mPreviewOutput);
            fragmentRoots.push_back(op);
            b.outputs.color = previewColor(pass.variableOf(mCompiled.root, mPreviewOutput));
        } else {
            // Vertex Position first: what the rest reads of the surface is where it moved to.
            std::vector<const CompileInput*> order;
            for (const CompileInput& in : root().inputs) {
                if (in.name == "Vertex Position") order.insert(order.begin(), &in);
                else order.push_back(&in);
            }
            for (const CompileInput* input : order) {
                const CompileInput& in = *input;
                if (std::find(inputs.begin(), inputs.end(), in.name) == inputs.end()) continue;
                bool connected = in.source >= 0 || in.published;
                if (in.name == "Vertex Position" && !connected) continue;
                if (!connected && in.binding.empty() && isZero(in.value)) continue;
                std::vector<int> deps;
                std::string expression = pass.input(root(), in, deps, b.uniforms);
                auto& roots = in.name == "Vertex Position" ? vertexRoots : fragmentRoots;
                roots.insert(roots.end(), deps.begin(), deps.end());
                if (in.name == "Color") b.outputs.color = expression;
                if (in.name == "Alpha") b.outputs.alpha = expression;
                if (in.name == "Emission") b.outputs.emission = expression;
                if (in.name == "Vertex Position") {
                    vertexRoots.push_back(pass.moveVertices(deps.empty() ? -1 : deps.front(), expression));
                    b.worldPosition = "movedWorldPosition";
                }
            }
        }
        if (b.worldPosition.empty()) {
            int op = pass.builtinOp("worldPosition");
            vertexRoots.push_back(op);
            b.worldPosition = "worldPosition";
        }
        b.ops = std::move(pass.ops);
        place(b.ops, mOptions.placement, mResult.diagnostics);
        b.slots = schedule(b, fragmentRoots, vertexRoots);
        return b;
    }

    std::string previewColor(const std::string& variable) const {
        SlotType type = SlotType::Float;
        for (const auto& out : root().outputs) {
            if (out.name == mPreviewOutput) type = out.type;
        }
        switch (componentCount(type)) {
            case 1:
                return "vec3(" + variable + ")";
            case 2:
                return "vec3(" + variable + ", 0.0)";
            case 3:
                return variable;
            case 4:
                return variable + ".rgb";
            default:
                return "vec3(0.5)";
        }
    }

    // Which ops each stage emits and which values cross between them; returns the slots.
    int schedule(BuiltPass& b, const std::vector<int>& fragmentRoots,
                 const std::vector<int>& vertexRoots) {
        std::vector<Op>& ops = b.ops;
        std::function<void(int)> needVertex = [&](int index) {
            Op& op = ops[static_cast<size_t>(index)];
            if (op.inVertex) return;
            op.inVertex = true;
            if (op.fragmentOnly) {
                mResult.diagnostics.push_back(
                    {Code::StageConflict, Severity::Error, op.id, {},
                     "this is needed per vertex (it moves the vertices, or is forced to the "
                     "vertex stage) but reads a value that exists only per fragment: a texture, "
                     "or the light's attenuation or shadow"});
            }
            for (int dep : op.deps) needVertex(dep);
        };
        std::function<void(int)> needFragment = [&](int index) {
            Op& op = ops[static_cast<size_t>(index)];
            if (op.stage == Stage::Vertex && PassBuilder::interpolable(op)) {
                op.interpolated = true;
                needVertex(index);
                return;
            }
            if (op.inFragment) return;
            op.inFragment = true;
            for (int dep : op.deps) needFragment(dep);
        };
        for (int op : vertexRoots) needVertex(op);
        if (b.mode != Mode::ShadowCaster) {
            for (int op : fragmentRoots) needFragment(op);
        }
        assignGuards(ops, fragmentRoots, vertexRoots);
        for (const Op& reader : ops) {
            if (!reader.inFragment) continue;
            bool wantsUnit = !reader.builtin || reader.builtin->unitInputs;
            for (int dep : reader.deps) {
                Op& d = ops[static_cast<size_t>(dep)];
                if (d.interpolated && wantsUnit) d.renormalize = true;
            }
        }
        for (const Op& op : ops) {
            if (!op.interpolated) continue;
            for (const auto& v : op.variables) {
                b.interpolants.push_back(
                    {v.name, v.type, v.normalized && op.renormalize, 0, 0, op.id, op.fragmentGuard});
            }
        }
        b.vectorSlots = pack(b.interpolants);
        int slots = b.vectorSlots;
        for (const auto& i : b.interpolants) {
            if (isMatrix(i.type)) slots += i.type == SlotType::Mat3 ? 3 : 4;
        }
        if (slots > mOptions.maxInterpolators) {
            std::set<NodeId> nodes;
            for (const auto& i : b.interpolants) nodes.insert(i.node);
            for (NodeId node : nodes) {
                mResult.diagnostics.push_back(
                    {Code::Interpolators, Severity::Error, node, {},
                     std::to_string(slots) + " vec4 interpolators are needed between the vertex "
                     "and the fragment stage and " + std::to_string(mOptions.maxInterpolators) +
                     " fit: force some of the nodes that feed them to the fragment stage"});
            }
        }
        return slots;
    }

    // Which keyword each op is emitted under, per stage: "" when any reader needs it always,
    // a keyword K when it is read only by code that runs with K (a guarded built-in's inputs,
    // and what only they read). Readers come after what they read, so one backward sweep.
    static void assignGuards(std::vector<Op>& ops, const std::vector<int>& fragmentRoots,
                             const std::vector<int>& vertexRoots) {
        const std::string kUnreached = "\x01";
        std::vector<std::string> fragment(ops.size(), kUnreached), vertex(ops.size(), kUnreached);
        auto meet = [&](std::string& into, const std::string& guard) {
            into = into == kUnreached || into == guard ? guard : std::string();
        };
        for (int r : fragmentRoots) meet(fragment[static_cast<size_t>(r)], "");
        for (int r : vertexRoots) meet(vertex[static_cast<size_t>(r)], "");
        for (int i = static_cast<int>(ops.size()) - 1; i >= 0; --i) {
            Op& op = ops[static_cast<size_t>(i)];
            std::string own = op.builtin && (op.light || !op.builtin->light) ? op.builtin->guard : "";
            auto passOn = [&](const std::string& g) { return g.empty() ? own : g; };
            std::string& f = fragment[static_cast<size_t>(i)];
            std::string& v = vertex[static_cast<size_t>(i)];
            // An interpolated value is written in the vertex stage when it is read.
            if (op.interpolated && f != kUnreached) meet(v, f);
            if (op.inFragment && f != kUnreached) {
                for (int dep : op.deps) meet(fragment[static_cast<size_t>(dep)], passOn(f));
            }
            if (op.inVertex && v != kUnreached) {
                for (int dep : op.deps) meet(vertex[static_cast<size_t>(dep)], passOn(v));
            }
        }
        for (size_t i = 0; i < ops.size(); ++i) {
            ops[i].fragmentGuard = fragment[i] == kUnreached ? "" : fragment[i];
            ops[i].vertexGuard = vertex[i] == kUnreached ? "" : vertex[i];
        }
    }

    // The keyword lines of a pass, each with whether the vertex stage reads it (then it is
    // `multi_compile`, else `multi_compile_fragment`: one vertex program for all).
    static std::vector<std::pair<std::string, bool>> keywordLines(const BuiltPass& b) {
        std::vector<std::pair<std::string, bool>> lines;
        std::set<std::string> vertexKeywords;
        for (const Op& op : b.ops) {
            if (!op.inVertex && !op.inFragment) continue;
            for (const auto& k : op.keywords) {
                auto it = std::find_if(lines.begin(), lines.end(), [&](const auto& l) { return l.first == k; });
                if (it == lines.end()) it = lines.insert(lines.end(), {k, false});
                it->second = it->second || op.inVertex;
            }
            if (op.inVertex && !op.vertexGuard.empty()) vertexKeywords.insert(op.vertexGuard);
        }
        for (const auto& i : b.interpolants) {
            if (!i.guard.empty()) vertexKeywords.insert(i.guard);
        }
        for (auto& [line, vertex] : lines) {
            std::stringstream words(line);
            for (std::string word; words >> word;) vertex = vertex || vertexKeywords.count(word) > 0;
        }
        // Light types first, as effect files conventionally order them.
        std::stable_sort(lines.begin(), lines.end(), [](const auto& x, const auto& y) {
            return (x.first.rfind("POINT", 0) == 0) > (y.first.rfind("POINT", 0) == 0);
        });
        return lines;
    }

    // [SECTION] Text
    void write(Writer& w, std::vector<BuiltPass>& passes) {
        w.line("// Generated by Loom's shader graph compiler: edit the graph, not this file.");
        w.line("Shader \"Graph/" + mOptions.name + "\" {");
        writeProperties(w);
        w.line("    SubShader {");
        w.line("        Tags { \"Queue\" = \"" + queueTag(mState.queue) + "\" }");
        if (mState.cull != "back") w.line("        Cull " + capitalised(mState.cull));
        for (auto& pass : passes) writePass(w, pass);
        w.line("    }");
        w.line("}");
    }

    void writeProperties(Writer& w) {
        w.line("    Properties {");
        for (const auto& p : mProperties.published) {
            if (p.kind == PropertyKind::Texture || p.kind == PropertyKind::Cube) continue;
            std::string kind(propertyKindName(p.kind));
            if (p.kind == PropertyKind::Range && p.range) {
                kind = "Range(" + number(p.range->min) + ", " + number(p.range->max) + ")";
            }
            std::vector<double> numbers;
            if (auto* d = std::get_if<double>(&p.value)) numbers = {*d};
            if (auto* v = std::get_if<std::vector<double>>(&p.value)) numbers = *v;
            if (numbers.empty()) numbers = {0.0};
            std::string value;
            if (p.kind == PropertyKind::Float || p.kind == PropertyKind::Range) {
                value = number(numbers[0]);
            } else {
                if (numbers.size() < 4) numbers.resize(4, p.kind == PropertyKind::Color ? 1.0 : 0.0);
                value = "(";
                for (size_t i = 0; i < 4; ++i) value += (i ? ", " : "") + number(numbers[i]);
                value += ")";
            }
            w.line("        " + p.name + " (\"" + p.displayName + "\", " + kind + ") = " + value,
                   p.slot.node);
        }
        for (const auto& t : mProperties.textures) {
            std::string display = t.displayName.empty() ? t.name.substr(1) : t.displayName;
            w.line("        " + t.name + " (\"" + display + "\", " +
                   (t.type == SlotType::Cube ? "Cube" : "2D") + ") = \"" + t.defaultName + "\" {}");
        }
        w.line("    }");
    }

    void writePass(Writer& w, BuiltPass& b) {
        std::string in = kIndent;
        w.line("        Pass {");
        w.line(in + "Name \"" + passName(b.mode) + "\"");
        w.line(in + "Tags { \"LightMode\" = \"" + lightModeName(b.mode) + "\" }");
        if (b.mode == Mode::Base) {
            if (mState.blend == "alpha") w.line(in + "Blend SrcAlpha OneMinusSrcAlpha");
            if (mState.blend == "additive") w.line(in + "Blend One One");
            if (!mState.depthWrite) w.line(in + "ZWrite Off");
        } else if (b.mode == Mode::Light) {
            w.line(in + (mState.blend == "alpha" ? "Blend SrcAlpha One" : "Blend One One"));
            w.line(in + "ZWrite Off");
        }
        w.line(in + "GLSLPROGRAM");
        for (const auto& [line, vertex] : keywordLines(b)) {
            w.line(in + (vertex ? "#pragma multi_compile " : "#pragma multi_compile_fragment ") + line);
        }
        w.line(in + "#include \"Loom.glsl\"");
        std::set<std::string> uniforms = b.uniforms;
        for (const Op& op : b.ops) {
            if (op.inVertex || op.inFragment) uniforms.insert(op.uniforms.begin(), op.uniforms.end());
        }
        for (const auto& u : uniforms) w.line(in + declarationOf(u, mProperties));
        writeVertex(w, b);
        writeFragment(w, b);
        w.line(in + "ENDGLSL");
        w.line("        }");
    }

    void writeFunctions(Writer& w, const std::vector<Op>& ops, bool vertex) {
        std::set<std::string> written;
        for (const Op& op : ops) {
            if (!(vertex ? op.inVertex : op.inFragment) || op.functions.empty()) continue;
            if (!written.insert(op.functions).second) continue;
            for (const auto& line : splitLines(op.functions)) w.line(kIndent + line, op.id);
        }
    }

    // Consecutive ops under the same keyword share one #if.
    static void writeGuard(Writer& w, std::string& open, const std::string& guard) {
        if (open == guard) return;
        if (!open.empty()) w.line(std::string(kIndent) + "#endif");
        if (!guard.empty()) w.line(std::string(kIndent) + "#if defined(" + guard + ")");
        open = guard;
    }

    void writeOps(Writer& w, const std::vector<Op>& ops, bool vertex) {
        std::string open;
        for (const Op& op : ops) {
            if (!(vertex ? op.inVertex : op.inFragment)) continue;
            writeGuard(w, open, vertex ? op.vertexGuard : op.fragmentGuard);
            for (const auto& line : op.code) {
                bool directive = !line.empty() && line[0] == '#';
                w.line(std::string(kIndent) + (directive ? "" : "    ") + line, op.id);
            }
        }
        writeGuard(w, open, "");
    }

    std::vector<int> slotFill(const BuiltPass& b) const {
        std::vector<int> fill(static_cast<size_t>(b.vectorSlots), 0);
        for (const auto& i : b.interpolants) {
            if (!isMatrix(i.type)) fill[static_cast<size_t>(i.slot)] += componentCount(i.type);
        }
        return fill;
    }

    // `out` (vertex) or `in` (fragment) declarations of the slots, guarded where they are.
    void writeDeclarations(Writer& w, const BuiltPass& b, const char* direction) {
        std::vector<int> fill = slotFill(b);
        std::vector<std::string> guards(fill.size());
        for (const auto& i : b.interpolants) {
            if (!isMatrix(i.type)) guards[static_cast<size_t>(i.slot)] = i.guard;
        }
        std::string open;
        for (size_t s = 0; s < fill.size(); ++s) {
            writeGuard(w, open, guards[s]);
            w.line(std::string(kIndent) + direction + " " + std::string(vectorType(fill[s])) + " loom_v" +
                   std::to_string(s) + ";");
        }
        for (const auto& i : b.interpolants) {
            if (!isMatrix(i.type)) continue;
            writeGuard(w, open, i.guard);
            w.line(std::string(kIndent) + direction + " " + std::string(glslTypeName(i.type)) + " loom_m" +
                   std::to_string(i.slot) + ";");
        }
        writeGuard(w, open, "");
    }

    void writeVertex(Writer& w, const BuiltPass& b) {
        std::string in = kIndent;
        w.line(in + "#ifdef VERTEX");
        writeFunctions(w, b.ops, true);
        std::vector<int> fill = slotFill(b);
        writeDeclarations(w, b, "out");
        w.line(in + "void main() {");
        writeOps(w, b.ops, true);
        std::string open;
        for (const auto& i : b.interpolants) {
            if (!isMatrix(i.type)) continue;
            writeGuard(w, open, i.guard);
            w.line(in + "    loom_m" + std::to_string(i.slot) + " = " + i.variable + ";", i.node);
        }
        for (size_t s = 0; s < fill.size(); ++s) {
            std::vector<const Interpolant*> parts;
            for (const auto& i : b.interpolants) {
                if (!isMatrix(i.type) && i.slot == static_cast<int>(s)) parts.push_back(&i);
            }
            std::sort(parts.begin(), parts.end(),
                      [](const Interpolant* a, const Interpolant* c) { return a->offset < c->offset; });
            std::string value = parts.size() == 1 ? parts[0]->variable : std::string(vectorType(fill[s])) + "(";
            if (parts.size() > 1) {
                for (size_t p = 0; p < parts.size(); ++p) value += (p ? ", " : "") + parts[p]->variable;
                value += ")";
            }
            writeGuard(w, open, parts[0]->guard);
            w.line(in + "    loom_v" + std::to_string(s) + " = " + value + ";", parts[0]->node);
        }
        writeGuard(w, open, "");
        w.line(in + "    gl_Position = loom_worldToClip(" + b.worldPosition + ");");
        w.line(in + "}");
        w.line(in + "#endif");
    }

    void writeFragment(Writer& w, const BuiltPass& b) {
        std::string in = kIndent;
        w.line(in + "#ifdef FRAGMENT");
        writeFunctions(w, b.ops, false);
        std::vector<int> fill = slotFill(b);
        writeDeclarations(w, b, "in");
        if (b.mode != Mode::ShadowCaster) w.line(in + "out vec4 fragColor;");
        w.line(in + "void main() {");
        std::string open;
        for (const auto& i : b.interpolants) {
            writeGuard(w, open, i.guard);
            if (isMatrix(i.type)) {
                w.line(in + "    " + std::string(glslTypeName(i.type)) + " " + i.variable + " = loom_m" +
                           std::to_string(i.slot) + ";",
                       i.node);
                continue;
            }
            int n = componentCount(i.type);
            std::string read = "loom_v" + std::to_string(i.slot);
            if (n != fill[static_cast<size_t>(i.slot)]) read += "." + std::string(swizzleFor(i.offset, n));
            if (i.normalized) read = "normalize(" + read + ")";
            w.line(in + "    " + std::string(glslTypeName(i.type)) + " " + i.variable + " = " + read + ";",
                   i.node);
        }
        writeGuard(w, open, "");
        writeOps(w, b.ops, false);
        if (b.mode != Mode::ShadowCaster) {
            std::string color = b.outputs.color;
            if (b.mode == Mode::Base && !b.outputs.emission.empty()) {
                color = color.empty() ? b.outputs.emission : color + " + " + b.outputs.emission;
            }
            if (color.empty()) color = "vec3(0.0)";
            std::string alpha = !b.outputs.alpha.empty() ? b.outputs.alpha
                                : b.mode == Mode::Light ? "0.0" : "1.0";
            w.line(in + "    fragColor = vec4(" + color + ", " + alpha + ");", root().id);
        }
        w.line(in + "}");
        w.line(in + "#endif");
    }

    void describe(const std::vector<BuiltPass>& passes) {
        for (const auto& t : mProperties.textures) {
            if (t.path.empty()) continue;
            if (t.type == SlotType::Cube) {
                mResult.textures[t.name] = {{"cube", t.path}};
            } else if (t.linear) {
                mResult.textures[t.name] = {{"path", t.path}, {"linear", true}};
            } else {
                mResult.textures[t.name] = t.path;
            }
        }
        for (const auto& b : passes) {
            CompiledPass pass;
            pass.name = passName(b.mode);
            pass.lightMode = lightModeName(b.mode);
            for (const auto& line : keywordLines(b)) pass.keywordLines.push_back(line.first);
            pass.interpolatorSlots = b.slots;
            for (const Op& op : b.ops) {
                if (!op.inVertex && !op.inFragment) continue;
                for (const auto& v : op.variables) {
                    pass.values.push_back({op.id, v.name, op.stage, op.interpolated});
                }
            }
            mResult.passes.push_back(std::move(pass));
        }
    }

    const Graph& mGraph;
    const NodeLibrary& mLibrary;
    const CompilerOptions& mOptions;
    CompileGraph mCompiled;
    CompiledEffect mResult;
    Properties mProperties;
    RenderState mState;
    std::string mPreviewOutput;
};

}  // namespace

CompiledEffect compileGraph(const Graph& graph, const NodeLibrary& library,
                            const CompilerOptions& options) {
    return Compiler(graph, library, options).run();
}

}  // namespace loom::sg
