// Effect writing, the compiler's last phase (compiler.h), and the Compiler that drives the
// phases: takes a graph, builds its compile graph and optimises it, has the passes built,
// placed and packed (compile_passes.cpp, compile_placement.cpp, compile_interpolators.cpp),
// and gives the CompiledEffect: the effect file text (Properties from published slots and
// textures, render state from the Output node, keyword lines only where a value needs them,
// then the GLSL of each stage), its source map, a description of each pass, and the
// diagnostics of every phase.
#include <algorithm>
#include <cctype>
#include <sstream>

#include "compiler/compiler_internal.h"
#include "compiler/optimise.h"

namespace loom::sg {

NodeId SourceMap::nodeAt(int line) const {
    if (line < 1 || line > static_cast<int>(lines.size())) return kNoNode;
    return lines[static_cast<size_t>(line - 1)];
}

namespace compiler {
namespace {

// [SECTION] Text and the source map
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

std::string_view swizzleFor(int offset, int count) {
    static const std::string kLetters = "xyzw";
    return std::string_view(kLetters).substr(static_cast<size_t>(offset),
                                             static_cast<size_t>(count));
}

std::string_view vectorType(int count) {
    static const char* kTypes[] = {"float", "float", "vec2", "vec3", "vec4"};
    return kTypes[std::clamp(count, 0, 4)];
}

// [SECTION] Render state, pass names, declarations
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
    static const std::map<std::string, std::string> kTags = {{"background", "Background"},
                                                             {"geometry", "Geometry"},
                                                             {"alphatest", "AlphaTest"},
                                                             {"transparent", "Transparent"},
                                                             {"overlay", "Overlay"}};
    auto it = kTags.find(queue);
    return it == kTags.end() ? "Geometry" : it->second;
}

std::string capitalised(std::string text) {
    if (!text.empty()) {
        text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    }
    return text;
}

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

// A published property's default, as the Properties block writes it.
std::string propertyValue(const MaterialProperty& p) {
    std::vector<double> numbers;
    if (auto* d = std::get_if<double>(&p.value)) numbers = {*d};
    if (auto* v = std::get_if<std::vector<double>>(&p.value)) numbers = *v;
    if (numbers.empty()) numbers = {0.0};
    if (p.kind == PropertyKind::Float || p.kind == PropertyKind::Range) return number(numbers[0]);
    if (numbers.size() < 4) numbers.resize(4, p.kind == PropertyKind::Color ? 1.0 : 0.0);
    std::string value = "(";
    for (size_t i = 0; i < 4; ++i) value += (i ? ", " : "") + number(numbers[i]);
    return value + ")";
}

// The keyword lines of a pass, each with whether the vertex stage reads it (then it is
// `multi_compile`, else `multi_compile_fragment`: one vertex program for all).
std::vector<std::pair<std::string, bool>> keywordLines(const BuiltPass& b) {
    std::vector<std::pair<std::string, bool>> lines;
    std::set<std::string> vertexKeywords;
    for (const Op& op : b.ops) {
        if (!op.inVertex && !op.inFragment) continue;
        for (const auto& k : op.keywords) {
            auto it = std::find_if(lines.begin(), lines.end(),
                                   [&](const auto& l) { return l.first == k; });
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

// [SECTION] The stages' GLSL
// Consecutive ops under the same keyword share one #if.
void writeGuard(Writer& w, std::string& open, const std::string& guard) {
    if (open == guard) return;
    if (!open.empty()) w.line(std::string(kIndent) + "#endif");
    if (!guard.empty()) w.line(std::string(kIndent) + "#if defined(" + guard + ")");
    open = guard;
}

void writeFunctions(Writer& w, const std::vector<Op>& ops, bool vertex) {
    std::set<std::string> written;
    for (const Op& op : ops) {
        if (!(vertex ? op.inVertex : op.inFragment) || op.functions.empty()) continue;
        if (!written.insert(op.functions).second) continue;
        for (const auto& line : splitLines(op.functions)) w.line(kIndent + line, op.id);
    }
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

std::vector<int> slotFill(const BuiltPass& b) {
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
        w.line(std::string(kIndent) + direction + " " + std::string(vectorType(fill[s])) +
               " loom_v" + std::to_string(s) + ";");
    }
    for (const auto& i : b.interpolants) {
        if (!isMatrix(i.type)) continue;
        writeGuard(w, open, i.guard);
        w.line(std::string(kIndent) + direction + " " + std::string(glslTypeName(i.type)) +
               " loom_m" + std::to_string(i.slot) + ";");
    }
    writeGuard(w, open, "");
}

// The vertex stage writes each matrix, then each vec4 slot with the values packed into it.
void writeInterpolantWrites(Writer& w, const BuiltPass& b) {
    std::string in = kIndent;
    std::vector<int> fill = slotFill(b);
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
        std::string value =
            parts.size() == 1 ? parts[0]->variable : std::string(vectorType(fill[s])) + "(";
        if (parts.size() > 1) {
            for (size_t p = 0; p < parts.size(); ++p) {
                value += (p ? ", " : "") + parts[p]->variable;
            }
            value += ")";
        }
        writeGuard(w, open, parts[0]->guard);
        w.line(in + "    loom_v" + std::to_string(s) + " = " + value + ";", parts[0]->node);
    }
    writeGuard(w, open, "");
}

// The fragment stage reads each interpolant back out of its slot.
void writeInterpolantReads(Writer& w, const BuiltPass& b) {
    std::string in = kIndent;
    std::vector<int> fill = slotFill(b);
    std::string open;
    for (const auto& i : b.interpolants) {
        writeGuard(w, open, i.guard);
        if (isMatrix(i.type)) {
            w.line(in + "    " + std::string(glslTypeName(i.type)) + " " + i.variable +
                       " = loom_m" + std::to_string(i.slot) + ";",
                   i.node);
            continue;
        }
        int n = componentCount(i.type);
        std::string read = "loom_v" + std::to_string(i.slot);
        if (n != fill[static_cast<size_t>(i.slot)]) {
            read += "." + std::string(swizzleFor(i.offset, n));
        }
        if (i.normalized) read = "normalize(" + read + ")";
        w.line(
            in + "    " + std::string(glslTypeName(i.type)) + " " + i.variable + " = " + read + ";",
            i.node);
    }
    writeGuard(w, open, "");
}

void writeVertex(Writer& w, const BuiltPass& b) {
    std::string in = kIndent;
    w.line(in + "#ifdef VERTEX");
    writeFunctions(w, b.ops, true);
    writeDeclarations(w, b, "out");
    w.line(in + "void main() {");
    writeOps(w, b.ops, true);
    writeInterpolantWrites(w, b);
    w.line(in + "    gl_Position = loom_worldToClip(" + b.worldPosition + ");");
    w.line(in + "}");
    w.line(in + "#endif");
}

// The pass's colour: the Base pass adds the emission; Light passes add up with alpha 0.
std::string fragColor(const BuiltPass& b) {
    std::string color = b.outputs.color;
    if (b.mode == Mode::Base && !b.outputs.emission.empty()) {
        color = color.empty() ? b.outputs.emission : color + " + " + b.outputs.emission;
    }
    if (color.empty()) color = "vec3(0.0)";
    std::string alpha = !b.outputs.alpha.empty() ? b.outputs.alpha
                        : b.mode == Mode::Light  ? "0.0"
                                                 : "1.0";
    return "vec4(" + color + ", " + alpha + ")";
}

void writeFragment(Writer& w, const BuiltPass& b, NodeId output) {
    std::string in = kIndent;
    w.line(in + "#ifdef FRAGMENT");
    writeFunctions(w, b.ops, false);
    writeDeclarations(w, b, "in");
    if (b.mode != Mode::ShadowCaster) w.line(in + "out vec4 fragColor;");
    w.line(in + "void main() {");
    writeInterpolantReads(w, b);
    writeOps(w, b.ops, false);
    if (b.mode != Mode::ShadowCaster) w.line(in + "    fragColor = " + fragColor(b) + ";", output);
    w.line(in + "}");
    w.line(in + "#endif");
}

// [SECTION] The Compiler: the phases in order, then the effect file
class Compiler {
public:
    Compiler(const Graph& graph, const NodeLibrary& library, const CompilerOptions& options)
        : mGraph(graph), mLibrary(library), mOptions(options) {}

    CompiledEffect run() {
        CompileOptions compileOptions;
        compileOptions.root = mOptions.preview;
        compileOptions.rootOutput = mOptions.previewOutput;
        mCompiled = buildCompileGraph(mGraph, mLibrary, compileOptions);
        mResult.diagnostics = mCompiled.diagnostics;
        if (mCompiled.root < 0 || hasErrors(mCompiled.diagnostics)) return std::move(mResult);
        optimise(mCompiled);
        mProperties.published = materialProperties(mGraph);
        for (const auto& p : mProperties.published) mProperties.names.insert(p.name);
        for (const auto& p : mProperties.published) mProperties.byName[p.name] = &p;
        if (!preview()) mState = renderState(root());
        if (preview() && !choosePreviewOutput()) return std::move(mResult);

        // A lighting node's output is lit already: a lit preview of it is the same.
        bool readsLight = colorReadsLight(mCompiled, preview(), mPreviewOutput, mProperties);
        mLitPreview = preview() && mOptions.previewLit && !readsLight;
        std::vector<BuiltPass> passes;
        passes.push_back(build(Mode::Base));
        if (readsLight || mLitPreview) {
            passes.push_back(build(Mode::Light));
        }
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
            mResult.diagnostics.push_back({Code::NoOutput,
                                           Severity::Error,
                                           root().id,
                                           {},
                                           root().type + " has no output to preview"});
            return false;
        }
        mPreviewOutput =
            mCompiled.rootOutput.empty() ? root().outputs[0].name : mCompiled.rootOutput;
        for (const auto& out : root().outputs) {
            if (!mCompiled.rootOutput.empty()) break;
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

    bool displaced() const {
        if (preview() && mCompiled.output < 0) return false;
        const CompileNode& output =
            preview() ? mCompiled.nodes[static_cast<size_t>(mCompiled.output)] : root();
        for (const auto& in : output.inputs) {
            if (in.name == "Vertex Position" && (in.source >= 0 || in.published)) return true;
        }
        return false;
    }

    BuiltPass build(Mode mode) {
        BuiltPass pass =
            buildPass(mCompiled, {mode, rootInputs(mode), preview(), mPreviewOutput, mLitPreview},
                      mProperties);
        place(pass.ops, mOptions.placement, mResult.diagnostics);
        schedule(pass, mResult.diagnostics);
        packInterpolants(pass, mOptions.maxInterpolators, mResult.diagnostics);
        return pass;
    }

    void write(Writer& w, const std::vector<BuiltPass>& passes) const {
        w.line("// Generated by Loom's shader graph compiler: edit the graph, not this file.");
        w.line("Shader \"Graph/" + mOptions.name + "\" {");
        writeProperties(w);
        w.line("    SubShader {");
        w.line("        Tags { \"Queue\" = \"" + queueTag(mState.queue) + "\" }");
        if (mState.cull != "back") w.line("        Cull " + capitalised(mState.cull));
        for (const auto& pass : passes) writePass(w, pass);
        w.line("    }");
        w.line("}");
    }

    void writeProperties(Writer& w) const {
        w.line("    Properties {");
        for (const auto& p : mProperties.published) {
            if (p.kind == PropertyKind::Texture || p.kind == PropertyKind::Cube) continue;
            std::string kind(propertyKindName(p.kind));
            if (p.kind == PropertyKind::Range && p.range) {
                kind = "Range(" + number(p.range->min) + ", " + number(p.range->max) + ")";
            }
            w.line("        " + p.name + " (\"" + p.displayName + "\", " + kind +
                       ") = " + propertyValue(p),
                   p.slot.node);
        }
        for (const auto& t : mProperties.textures) {
            std::string display = t.displayName.empty() ? t.name.substr(1) : t.displayName;
            w.line("        " + t.name + " (\"" + display + "\", " +
                   (t.type == SlotType::Cube ? "Cube" : "2D") + ") = \"" + t.defaultName + "\" {}");
        }
        w.line("    }");
    }

    void writeRenderState(Writer& w, Mode mode) const {
        std::string in = kIndent;
        if (mode == Mode::Base) {
            if (mState.blend == "alpha") w.line(in + "Blend SrcAlpha OneMinusSrcAlpha");
            if (mState.blend == "additive") w.line(in + "Blend One One");
            if (!mState.depthWrite) w.line(in + "ZWrite Off");
        } else if (mode == Mode::Light) {
            w.line(in + (mState.blend == "alpha" ? "Blend SrcAlpha One" : "Blend One One"));
            w.line(in + "ZWrite Off");
        }
    }

    void writePass(Writer& w, const BuiltPass& b) const {
        std::string in = kIndent;
        w.line("        Pass {");
        w.line(in + "Name \"" + passName(b.mode) + "\"");
        w.line(in + "Tags { \"LightMode\" = \"" + lightModeName(b.mode) + "\" }");
        writeRenderState(w, b.mode);
        w.line(in + "GLSLPROGRAM");
        for (const auto& [line, vertex] : keywordLines(b)) {
            w.line(in + (vertex ? "#pragma multi_compile " : "#pragma multi_compile_fragment ") +
                   line);
        }
        w.line(in + "#include \"Loom.glsl\"");
        std::set<std::string> uniforms = b.uniforms;
        for (const Op& op : b.ops) {
            if (op.inVertex || op.inFragment) {
                uniforms.insert(op.uniforms.begin(), op.uniforms.end());
            }
        }
        for (const auto& u : uniforms) w.line(in + declarationOf(u, mProperties));
        writeVertex(w, b);
        writeFragment(w, b, root().id);
        w.line(in + "ENDGLSL");
        w.line("        }");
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
    bool mLitPreview = false;
};

}  // namespace
}  // namespace compiler

CompiledEffect compileGraph(const Graph& graph, const NodeLibrary& library,
                            const CompilerOptions& options) {
    return compiler::Compiler(graph, library, options).run();
}

}  // namespace loom::sg
