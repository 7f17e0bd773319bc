// Pass building, the compiler's second phase (compiler.h): takes the optimised compile graph
// and a pass (Base, Light or ShadowCaster; or a node's preview) and gives the pass's ops,
// each one value (or a few) with its GLSL statements, the ops it reads and what decides its
// stage: linearity, vertex attributes, fragment-only reads, a forced stage, the light. It
// walks from the Output node's inputs through each node's snippet for that pass, so what
// only a lighting node's Light-pass code reads is absent from the Base pass. The uniforms and
// textures the ops read are registered in the compiler's Properties.
#include <algorithm>
#include <cctype>
#include <functional>
#include <optional>

#include "compiler/compiler_internal.h"
#include "nodes/snippets.h"

namespace loom::sg::compiler {

// [SECTION] Texture uniforms
namespace {

// "_" and the owner's words in PascalCase: "Normal Map" -> "_NormalMap".
std::string uniformNameFor(const std::string& owner) {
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
    return base;
}

const TextureUniform* findTexture(const std::vector<TextureUniform>& textures, SlotType type,
                                  const std::string& value, bool named, bool linear,
                                  const std::string& publishedName) {
    for (const auto& t : textures) {
        if (!publishedName.empty() && t.name == publishedName) return &t;
        if (publishedName.empty() && !t.published && t.type == type &&
            (named ? t.defaultName == value && t.path.empty() : t.path == value) &&
            t.linear == linear) {
            return &t;
        }
    }
    return nullptr;
}

}  // namespace

std::string Properties::texture(SlotType type, const std::string& value, bool linear,
                                const std::string& owner, const std::string& publishedName) {
    static const std::set<std::string> kNames = {"white", "black", "gray", "grey", "bump"};
    bool named = kNames.count(value) > 0;
    if (const TextureUniform* found =
            findTexture(textures, type, value, named, linear, publishedName)) {
        return found->name;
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
        std::string base = uniformNameFor(owner);
        t.name = base;
        for (int n = 2; names.count(t.name); ++n) t.name = base + std::to_string(n);
    }
    names.insert(t.name);
    textures.push_back(t);
    return t.name;
}

namespace {

// [SECTION] GLSL text of values and snippets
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
    bool same =
        std::all_of(numbers.begin(), numbers.end(), [&](double n) { return n == numbers[0]; });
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
    if (expression.find(';') != std::string::npos ||
        expression.find('{' + out + '}') != std::string::npos) {
        return std::nullopt;
    }
    return expression;
}

std::string declaration(SlotType type, const std::string& variable, const std::string& expression) {
    return std::string(glslTypeName(type)) + " " + variable + " = " + expression + ";";
}

bool readsAttributes(const std::string& glsl) {
    for (const char* attribute :
         {"loom_Position", "loom_Normal", "loom_Tangent", "loom_UV0", "loom_UV1"}) {
        if (glsl.find(attribute) != std::string::npos) return true;
    }
    return false;
}

// A node whose outputs are independent expressions (Light, Split, Time): one op per output.
bool outputsAreExpressions(const CompileNode& node) {
    return node.definition && node.definition->glsl.empty() && !node.definition->emit &&
           node.origin == NodeOrigin::User;
}

// A lighting node's snippet for the Base pass, where no light is drawn; else its own.
std::string snippetFor(const CompileNode& node, bool basePass) {
    if (node.origin == NodeOrigin::User && node.definition && basePass &&
        !node.definition->baseGlsl.empty()) {
        return node.definition->glslFor(node.settings, true);
    }
    return node.glsl;
}

const CompileInput* findInput(const CompileNode& node, const std::string& name) {
    for (const auto& in : node.inputs) {
        if (in.name == name) return &in;
    }
    return nullptr;
}

const CompileOutput* findOutput(const CompileNode& node, const std::string& name) {
    for (const auto& out : node.outputs) {
        if (out.name == name) return &out;
    }
    return nullptr;
}

// [SECTION] PassBuilder: the ops of one pass, each node and built-in value once
class PassBuilder {
public:
    PassBuilder(const CompileGraph& graph, Mode mode, Properties& properties)
        : mGraph(graph), mMode(mode), mProperties(properties) {}

    std::vector<Op> ops;

    // The GLSL expression of an input of compile node `node` (registering what it reads).
    std::string input(const CompileNode& node, const CompileInput& in, std::vector<int>& deps,
                      std::set<std::string>& uniforms) {
        if (in.source >= 0) {
            deps.push_back(nodeOp(in.source, in.sourceSlot));
            std::string variable = variableName(in.source, in.sourceSlot);
            return in.broadcast ? std::string(glslTypeName(in.type)) + "(" + variable + ")"
                                : variable;
        }
        if (in.type == SlotType::Texture2D || in.type == SlotType::Cube) {
            auto* text = std::get_if<std::string>(&in.value);
            std::string name =
                mProperties.texture(in.type, text ? *text : "white", node.type == "Normal Map",
                                    node.type, in.published ? in.property : "");
            uniforms.insert(name);
            return name;
        }
        if (in.published) {
            uniforms.insert(in.property);
            return publishedRead(in);
        }
        if (!in.binding.empty()) {
            if (auto variable = builtinRead(in.binding.substr(1), deps)) return *variable;
            return literalFor(Value{}, in.type);
        }
        return literalFor(in.value, in.type);
    }

    // The op computing `output` of compile node `index`. A node whose outputs are independent
    // expressions (Light, Split, Time) gets one op per output, so each is placed on its own:
    // the Light node's direction can go per vertex while its attenuation stays per fragment.
    int nodeOp(int index, const std::string& output) {
        const CompileNode& node = mGraph.nodes[static_cast<size_t>(index)];
        bool expressions = outputsAreExpressions(node);
        std::pair<int, std::string> key{index, expressions ? output : std::string()};
        if (auto it = mNodeOps.find(key); it != mNodeOps.end()) return it->second;
        Op op = opOfNode(index, node);
        if (expressions) {
            op.variables = variablesOf(index, node, &output);
            writeExpression(op, index, node, output);
        } else {
            op.variables = variablesOf(index, node, nullptr);
            writeSnippet(op, index, node);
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

    int builtinOp(const std::string& name) {
        bool moved = mMoved >= 0 && readsWorldPosition(name);
        if (moved && name == "worldPosition") return mMoved;
        std::string key = moved ? "moved:" + name : name;
        if (auto it = mBuiltinOps.find(key); it != mBuiltinOps.end()) return it->second;
        const BuiltinValue* builtin = findBuiltin(name);
        if (!builtin) return -1;
        Op op = opOfBuiltin(*builtin, moved ? movedName(name) : name);
        int at = static_cast<int>(ops.size());
        ops.push_back(std::move(op));
        mBuiltinOps[key] = at;
        return at;
    }

    // A preview's color lit as a matte surface, as the Lambert node lights it: the ambient in
    // the Base pass, each light with its attenuation and shadow in the Light pass.
    int litOp(int colorOp, const std::string& color) {
        Op op;
        op.deps.push_back(colorOp);
        op.light = lightPass();
        std::string lighting = lightPass() ? "max(dot($worldNormal, $lightDirection), 0.0) * "
                                             "($lightColor * ($lightAttenuation * $lightShadow / "
                                             "3.14159265))"
                                           : "$ambient";
        std::string expression = replaceBuiltins(lighting, [&](const std::string& name) {
            return builtinRead(name, op.deps).value_or("$" + name);
        });
        op.variables.push_back({"previewLit", SlotType::Vec3, false});
        op.code.push_back("vec3 previewLit = " + color + " * " + expression + ";");
        ops.push_back(std::move(op));
        return static_cast<int>(ops.size()) - 1;
    }

    std::string variableName(int index, const std::string& slot) const {
        const CompileNode& node = mGraph.nodes[static_cast<size_t>(index)];
        std::string base = identifier(node.origin == NodeOrigin::User        ? node.type
                                      : node.origin == NodeOrigin::Transform ? "transform"
                                                                             : "normalize");
        std::string name = base + "_" + std::to_string(node.id);
        if (node.origin != NodeOrigin::User) name += "_" + std::to_string(index);
        if (node.outputs.size() > 1) name += "_" + identifier(slot);
        return name;
    }

private:
    bool lightPass() const { return mMode == Mode::Light; }

    static std::string publishedRead(const CompileInput& in) {
        switch (in.type) {
            case SlotType::Color: return in.property + ".rgb";
            case SlotType::Vec2: return in.property + ".xy";
            case SlotType::Vec3: return in.property + ".xyz";
            default: return in.property;
        }
    }

    // The variable of built-in value `name` (its op joins `deps`); none for an unknown name.
    std::optional<std::string> builtinRead(const std::string& name, std::vector<int>& deps) {
        int dep = builtinOp(name);
        if (dep < 0) return std::nullopt;
        deps.push_back(dep);
        return ops[static_cast<size_t>(dep)].variables[0].name;
    }

    // What placement needs to know of a node before its code is read.
    Op opOfNode(int index, const CompileNode& node) const {
        const NodeDefinition* definition = node.definition;
        Op op;
        op.node = index;
        op.id = node.id;
        op.forced = node.stage;
        op.fragmentOnly = definition && definition->stage == Stage::Fragment;
        if (definition && definition->stage == Stage::Vertex) op.forced = Stage::Vertex;
        op.linear = node.origin == NodeOrigin::Transform || (definition && definition->linear);
        if (node.origin == NodeOrigin::Normalize) op.linear = false;
        op.additive = op.linear && definition && definition->additive;
        op.light = definition && definition->light && lightPass();
        if (definition && node.origin == NodeOrigin::User) {
            op.functions = definition->functionsFor(node.settings);
        }
        return op;
    }

    // The outputs an op declares: all of the node's, or only `only`.
    std::vector<Variable> variablesOf(int index, const CompileNode& node,
                                      const std::string* only) const {
        std::vector<Variable> variables;
        for (const auto& out : node.outputs) {
            if (only && out.name != *only) continue;
            variables.push_back({variableName(index, out.name), out.type, out.normalized});
        }
        return variables;
    }

    // One output of an expressions node, as one declaration.
    void writeExpression(Op& op, int index, const CompileNode& node, const std::string& output) {
        std::vector<PortDefinition> inPorts, outPorts;
        node.definition->portsFor(node.settings, inPorts, outPorts);
        for (const auto& port : outPorts) {
            if (port.name != output) continue;
            const CompileOutput* out = findOutput(node, port.name);
            if (!out) continue;
            std::string expression =
                expand(op, index, node, substituteSettings(port.expression, node.settings));
            op.code.push_back(declaration(out->type, variableName(index, out->name), expression));
        }
    }

    // The node's snippet: one declaration when it is a single assignment, else its outputs
    // declared and the snippet in a block of its own (its locals stay its own).
    void writeSnippet(Op& op, int index, const CompileNode& node) {
        std::string snippet = snippetFor(node, !lightPass());
        std::optional<std::string> single;
        if (node.outputs.size() == 1) single = singleAssignment(snippet, node.outputs[0].name);
        if (single) {
            const CompileOutput& out = node.outputs[0];
            std::string expression = expand(op, index, node, *single);
            op.code.push_back(declaration(out.type, variableName(index, out.name), expression));
            return;
        }
        for (const auto& out : node.outputs) {
            op.code.push_back(std::string(glslTypeName(out.type)) + " " +
                              variableName(index, out.name) + ";");
        }
        op.code.push_back("{");
        for (const auto& line : splitLines(expand(op, index, node, snippet))) {
            op.code.push_back("    " + line);
        }
        op.code.push_back("}");
    }

    // `text` with its placeholders filled in and its "$builtin" references read; what they
    // read joins the op's deps and uniforms.
    std::string expand(Op& op, int index, const CompileNode& node, const std::string& text) {
        std::string result;
        size_t at = 0;
        for (const Placeholder& p : placeholders(text)) {
            result += text.substr(at, p.begin - at);
            at = p.end;
            result += placeholderText(op, index, node, text, p);
        }
        result += text.substr(at);
        return replaceBuiltins(result, [&](const std::string& name) {
            return builtinRead(name, op.deps).value_or("$" + name);
        });
    }

    std::string placeholderText(Op& op, int index, const CompileNode& node, const std::string& text,
                                const Placeholder& p) {
        const CompileInput* in = findInput(node, p.name);
        const CompileOutput* out = findOutput(node, p.name);
        if (p.typeOf) {
            return in    ? std::string(glslTypeName(in->type))
                   : out ? std::string(glslTypeName(out->type))
                         : "float";
        }
        if (in) return input(node, *in, op.deps, op.uniforms);
        if (out) return variableName(index, out->name);
        return text.substr(p.begin, p.end - p.begin);  // reported by the compile graph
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

    // "viewDirection" -> "movedViewDirection".
    static std::string movedName(const std::string& name) {
        return "moved" +
               std::string(1,
                           static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])))) +
               name.substr(1);
    }

    Op opOfBuiltin(const BuiltinValue& builtin, const std::string& variable) {
        // Outside the Light pass a light's value is its stand-in: no keywords, no guard.
        bool standIn = builtin.light && !lightPass();
        std::string glsl = standIn ? builtin.baseGlsl : builtin.glsl;
        Op op;
        op.builtin = &builtin;
        op.light = builtin.light && lightPass();
        op.linear = builtin.linear;
        op.attributes = readsAttributes(glsl);
        op.fragmentOnly = builtin.stage == Stage::Fragment && !standIn;
        if (!standIn) op.keywords = builtin.keywords;
        std::string expression = replaceBuiltins(glsl, [&](const std::string& ref) {
            return builtinRead(ref, op.deps).value_or("$" + ref);
        });
        op.variables.push_back({variable, builtin.type, builtin.normalized});
        if (!builtin.guard.empty() && !standIn) {
            op.code = {"#if defined(" + builtin.guard + ")",
                       declaration(builtin.type, variable, expression), "#else",
                       declaration(builtin.type, variable, builtin.baseGlsl), "#endif"};
        } else {
            op.code.push_back(declaration(builtin.type, variable, expression));
        }
        return op;
    }

    const CompileGraph& mGraph;
    Mode mMode;
    Properties& mProperties;
    std::map<std::pair<int, std::string>, int> mNodeOps;
    std::map<std::string, int> mBuiltinOps;
    int mMoved = -1;  // the moved world position's op, after moveVertices()
};

// [SECTION] A pass from the Output node's inputs, or a node's preview
const CompileNode& rootOf(const CompileGraph& graph) {
    return graph.nodes[static_cast<size_t>(graph.root)];
}

std::string previewColor(const CompileNode& root, const std::string& output,
                         const std::string& variable) {
    SlotType type = SlotType::Float;
    for (const auto& out : root.outputs) {
        if (out.name == output) type = out.type;
    }
    switch (componentCount(type)) {
        case 1: return "vec3(" + variable + ")";
        case 2: return "vec3(" + variable + ", 0.0)";
        case 3: return variable;
        case 4: return variable + ".rgb";
        default: return "vec3(0.5)";
    }
}

// One input of the Output node: what it reads, and where the pass puts it.
void readOutputInput(PassBuilder& builder, const CompileNode& root, const CompileInput& in,
                     BuiltPass& pass) {
    std::vector<int> deps;
    std::string expression = builder.input(root, in, deps, pass.uniforms);
    auto& roots = in.name == "Vertex Position" ? pass.vertexRoots : pass.fragmentRoots;
    roots.insert(roots.end(), deps.begin(), deps.end());
    if (in.name == "Color") pass.outputs.color = expression;
    if (in.name == "Alpha") pass.outputs.alpha = expression;
    if (in.name == "Emission") pass.outputs.emission = expression;
    if (in.name == "Vertex Position") {
        pass.vertexRoots.push_back(
            builder.moveVertices(deps.empty() ? -1 : deps.front(), expression));
        pass.worldPosition = "movedWorldPosition";
    }
}

// A preview: the mesh moved as the Output node's Vertex Position moves it (when the compile
// graph kept the Output node), then the root's output as the color, lit when asked.
void buildPreview(PassBuilder& builder, const CompileGraph& graph, const PassRequest& request,
                  BuiltPass& pass) {
    if (graph.output >= 0) {
        const CompileNode& output = graph.nodes[static_cast<size_t>(graph.output)];
        for (const CompileInput& in : output.inputs) {
            if (in.name == "Vertex Position" && (in.source >= 0 || in.published))
                readOutputInput(builder, output, in, pass);
        }
    }
    if (request.mode == Mode::ShadowCaster) return;
    const std::string& out = request.previewOutput;
    int colorOp = builder.nodeOp(graph.root, out);
    std::string color = previewColor(rootOf(graph), out, builder.variableName(graph.root, out));
    if (request.previewLit) {
        pass.fragmentRoots.push_back(builder.litOp(colorOp, color));
        pass.outputs.color = "previewLit";
    } else {
        pass.fragmentRoots.push_back(colorOp);
        pass.outputs.color = color;
    }
}

void buildFromOutputNode(PassBuilder& builder, const CompileGraph& graph,
                         const std::vector<std::string>& inputs, BuiltPass& pass) {
    const CompileNode& root = rootOf(graph);
    // Vertex Position first: what the rest reads of the surface is where it moved to.
    std::vector<const CompileInput*> order;
    for (const CompileInput& in : root.inputs) {
        if (in.name == "Vertex Position") {
            order.insert(order.begin(), &in);
        } else {
            order.push_back(&in);
        }
    }
    for (const CompileInput* input : order) {
        const CompileInput& in = *input;
        if (std::find(inputs.begin(), inputs.end(), in.name) == inputs.end()) continue;
        bool connected = in.source >= 0 || in.published;
        if (in.name == "Vertex Position" && !connected) continue;
        if (!connected && in.binding.empty() && isZero(in.value)) continue;
        readOutputInput(builder, root, in, pass);
    }
}

}  // namespace

BuiltPass buildPass(const CompileGraph& graph, const PassRequest& request, Properties& properties) {
    BuiltPass pass;
    pass.mode = request.mode;
    PassBuilder builder(graph, request.mode, properties);
    if (request.preview) {
        buildPreview(builder, graph, request, pass);
    } else {
        buildFromOutputNode(builder, graph, request.rootInputs, pass);
    }
    if (pass.worldPosition.empty()) {
        pass.vertexRoots.push_back(builder.builtinOp("worldPosition"));
        pass.worldPosition = "worldPosition";
    }
    pass.ops = std::move(builder.ops);
    return pass;
}

bool colorReadsLight(const CompileGraph& graph, bool preview, const std::string& previewOutput,
                     Properties properties) {
    PassBuilder probe(graph, Mode::Light, properties);
    if (preview) {
        probe.nodeOp(graph.root, previewOutput);
    } else {
        std::vector<int> deps;
        std::set<std::string> uniforms;
        for (const CompileInput& in : rootOf(graph).inputs) {
            if (in.name == "Color") probe.input(rootOf(graph), in, deps, uniforms);
        }
    }
    return std::any_of(probe.ops.begin(), probe.ops.end(), [](const Op& op) { return op.light; });
}

}  // namespace loom::sg::compiler
