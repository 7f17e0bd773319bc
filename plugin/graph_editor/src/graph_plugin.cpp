// The shader graph plugin in the editor: registration, opening an object's graph material,
// and each frame — edits to the build worker, validated builds and their counts to the scene
// (AssetCache::generatedEffect), published values straight to the material's uniforms. Takes
// the editor's events; gives the scene the edited shader. Saving, previews, the panel and the
// inspector section are in their own files (graph_plugin_internal.h).
#include "plugin/graph_plugin.h"

#include <imgui.h>

#include <utility>

#include <shadergraph/compile_graph.h>

#include "graph_plugin_internal.h"
#include "plugin/graph_materials.h"

namespace loom::plugin {
namespace fs = std::filesystem;

namespace {

GraphEditorPlugin* gInstance = nullptr;

// An instance of a graph draws with the graph's effect, but its file holds no graph: it is
// edited in the inspector (docs/materials.md, "Material instances").
bool isGraphMaterial(const std::shared_ptr<Material>& material) {
    return material && !material->path.empty() && material->parent.empty() && material->effect &&
           material->effect->path.find("#graph") != std::string::npos;
}

}  // namespace

// [SECTION] Shared by the parts
std::vector<double> numbersOf(const sg::Value& value) {
    if (auto* d = std::get_if<double>(&value)) return {*d};
    if (auto* v = std::get_if<std::vector<double>>(&value)) return *v;
    return {};
}

void applyTextures(EditorContext& e, Material& material, const sg::CompiledEffect& effect,
                   const fs::path& materialFile) {
    // The `.mat` "properties" format, read as the asset cache reads a material file.
    std::vector<Diagnostic> problems;
    setMaterialValues(material, effect.textures, materialFile.string(), e.assets, problems);
    e.log.insert(e.log.end(), problems.begin(), problems.end());
}

// [SECTION] Registration and what tests watch
void registerGraphEditor() {
    static bool registered = false;
    if (registered) return;
    registered = true;
    registerGraphMaterials();
    registerEditorPlugin([] {
        auto plugin = std::make_unique<GraphEditorPlugin>();
        gInstance = plugin.get();
        return plugin;
    });
}

GraphEditorPlugin* GraphEditorPlugin::instance() {
    return gInstance;
}

GraphEditorPlugin::GraphEditorPlugin() : mState(std::make_unique<GraphPluginState>()) {}

GraphEditorPlugin::~GraphEditorPlugin() {
    if (gInstance == this) gInstance = nullptr;
}

GraphSession* GraphEditorPlugin::session() {
    return mState->session.get();
}

GraphEditor& GraphEditorPlugin::editor() {
    return mState->editor;
}

fs::path GraphEditorPlugin::unopenedFile() const {
    return mState->material && !mState->session ? fs::path(mState->material->path) : fs::path();
}

std::uint64_t GraphEditorPlugin::drawnRevision() const {
    return mState->drawnRevision;
}

bool GraphEditorPlugin::upToDate() const {
    const GraphPluginState& s = *mState;
    return s.session && s.drawnRevision == s.session->revision() && !s.compiler.busy();
}

std::chrono::steady_clock::time_point GraphEditorPlugin::drawnSince() const {
    return mState->drawnSince;
}

double GraphEditorPlugin::lastGlslangMs() const {
    return mState->lastBuild ? mState->lastBuild->glslangMs : 0.0;
}

bool GraphEditorPlugin::previewsUpToDate() const {
    const GraphPluginState& s = *mState;
    return s.session && s.previews.upToDate(*s.session) && s.onObject.upToDate(*s.session);
}

std::optional<Image> GraphEditorPlugin::previewPixels(int node) const {
    return mState->previews.pixels(node);
}

int GraphEditorPlugin::previewedOnObject() const {
    return mState->onObject.request().node;
}

NodeId GraphEditorPlugin::previewObject() const {
    return mState->onObject.object();
}

// [SECTION] The editor's events
void GraphEditorPlugin::onSelect(EditorContext& e, NodeId node) {
    // Preview on object draws on the object selected when it began: another one ends it.
    if (node != mState->onObject.object()) mState->onObject.stop(e);
    if (node == kNoNode || node >= static_cast<NodeId>(e.scene.nodes.size())) return;
    for (const MeshRenderer& r : e.scene.node(node).renderers) {
        if (mState->open(e, r.material)) return;
    }
}

void GraphEditorPlugin::onFrame(EditorContext& e, float) {
    GraphPluginState& s = *mState;
    if (!s.reopen.empty()) s.open(e, e.assets.material(std::exchange(s.reopen, {})));
    s.reloadIfChanged(e);
    if (!s.session) return;
    s.previews.update(e, *s.session, s.previewChoices(e), s.view);
    s.onObject.update(e, *s.session, s.editor.previewOutput(s.onObject.request().node));
    if (!s.checkEdits(e) && s.session->modified()) s.materialFile.saveIfDue(e, *s.session);
    if (std::optional<GraphBuild> build = s.compiler.take()) s.applyBuild(e, std::move(*build));
    if (std::optional<GraphCounts> counts = s.compiler.takeCounts()) s.applyCounts(*counts);
}

void GraphEditorPlugin::drawOverlay(EditorContext& e) {
    GraphPluginState& s = *mState;
    bool panelKeys = std::exchange(s.panelHasKeys, false);  // P there is the graph editor's
    if (!s.onObject.active() || !s.session || s.onObject.object() >= e.scene.nodes.size()) return;
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput && !io.KeyCtrl) {
        bool escape = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false);
        if (escape || (!panelKeys && ImGui::IsKeyPressed('P', false))) {
            s.onObject.stop(e);
            return;
        }
    }
    const sg::Node* node = sg::findNode(s.session->document().graph, s.onObject.request().node);
    std::string text = e.scene.node(s.onObject.object()).name + " shows " +
                       (node ? node->title() : std::string("?")) + " (Esc returns)";
    ImVec2 at{e.viewOrigin.x + 8.0f, e.viewOrigin.y + e.viewSize.y - 24.0f};
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    ImVec2 size = ImGui::CalcTextSize(text.c_str());
    dl->AddRectFilled({at.x - 4.0f, at.y - 2.0f}, {at.x + size.x + 4.0f, at.y + size.y + 2.0f},
                      IM_COL32(0, 0, 0, 150), 3.0f);
    dl->AddText(at, IM_COL32(90, 200, 255, 255), text.c_str());
}

// [SECTION] The asset browser's files
std::string GraphEditorPlugin::createAsset(EditorContext& e, const std::string& kind,
                                           const std::string& folder) {
    if (kind != "Graph Material") return {};
    fs::path file = writeTemplateMaterialIn(e, folder);
    if (!file.empty()) e.message("new graph material " + file.string());
    return file.string();
}

bool GraphEditorPlugin::openAsset(EditorContext& e, const std::string& file) {
    if (fs::path(file).extension() != ".mat") return false;
    return mState->open(e, e.assets.material(file));
}

// Called before the browser renames or deletes `from`: what is not saved yet goes into it,
// and the graph opens again from where it went (`to`) once it is there.
void GraphEditorPlugin::onAssetMoved(EditorContext& e, const std::string& from,
                                     const std::string& to) {
    GraphPluginState& s = *mState;
    if (!s.material || fs::path(s.material->path) != fs::path(from)) return;
    if (s.session && s.session->modified()) s.materialFile.save(e, *s.session);
    s.session.reset();
    s.material.reset();
    s.startOver(e);
    s.reopen = to;
}

// [SECTION] Opening a graph material
void GraphPluginState::startOver(EditorContext& e) {
    onObject.stop(e);
    editor.reset();
    lastBuild.reset();
    previews.clear();
    ++generation;
}

bool GraphPluginState::open(EditorContext& e, const std::shared_ptr<Material>& graphMaterial) {
    if (!isGraphMaterial(graphMaterial)) return false;
    fs::path file = graphMaterial->path;
    std::error_code ec;
    fs::file_time_type stamp = fs::last_write_time(file, ec);
    if (material == graphMaterial && (session || materialFile.stamp() == stamp)) return true;
    if (session && session->modified()) materialFile.save(e, *session);  // the last edit left
    sg::Diagnostics problems;
    const sg::NodeLibrary& library = libraryFor(file.parent_path(), &problems);
    sg::MaterialAsset asset = loadGraphFile(file, library, problems);
    material = graphMaterial;
    materialFile.opened(stamp);
    unopenedProblems.clear();
    if (sg::hasErrors(problems)) {
        // Editing what did load would save it over the file and lose the rest: show the
        // problems instead, and open the file when it changes (reloadIfChanged).
        for (const auto& p : problems) {
            Diagnostic d = toEngineDiagnostic(p, file.string());
            if (d.severity == Severity::Error) unopenedProblems.push_back(d.format());
            e.log.push_back(std::move(d));
        }
        session.reset();
        startOver(e);
        return true;
    }
    session = std::make_unique<GraphSession>(library, std::move(asset), file);
    view = GraphView();
    view.name = file.stem().string();
    seenRevision = session->revision();
    drawnRevision = requestedRevision = seenRevision;
    startOver(e);
    compiler.request(generation, seenRevision, session->document().graph, library, view.name);
    requestedRevision = seenRevision;
    return true;
}

bool GraphPluginState::createFor(EditorContext& e, NodeId node) {
    if (node == kNoNode || e.scene.node(node).renderers.empty()) return false;
    fs::path file = writeTemplateMaterial(e, node);
    if (file.empty()) return false;
    std::shared_ptr<Material> created = e.assets.material(file.string());
    for (MeshRenderer& r : e.scene.node(node).renderers) r.material = created;
    e.message("new graph material " + file.string() + " for " + e.scene.node(node).name);
    return open(e, created);
}

void GraphPluginState::reloadIfChanged(EditorContext& e) {
    // At the asset cache's polling interval; the undo history starts over.
    if (!material || (session && session->modified()) ||
        !materialFile.changedOnDisk(material->path))
        return;
    std::shared_ptr<Material> changed = std::move(material);
    bool hadSession = session != nullptr;
    session.reset();
    open(e, changed);
    if (hadSession) e.message("reloaded " + changed->path + ": it changed on disk");
}

// [SECTION] Edits, builds and counts
bool GraphPluginState::checkEdits(EditorContext& e) {
    if (session->revision() == seenRevision) return false;
    seenRevision = session->revision();
    afterEdit(e);
    return true;
}

void GraphPluginState::afterEdit(EditorContext& e) {
    GraphSession::Change change = session->lastChange();
    // Saved at once, and while a value is dragged at most every 100 ms (and the last one when
    // it stops: onFrame()).
    materialFile.saveIfDue(e, *session);
    if (change == GraphSession::Change::PublishedValue) {
        // No recompile: the uniforms change, and the GLSL is the same (only the effect's
        // Properties default differs, which the material's value overrides). A rebuilt
        // effect would make the renderer link every program again.
        applyPublishedValues();
    }
    // Nor for the layout (positions, window modes): the scene draws this revision already.
    if (change != GraphSession::Change::Structure && drawnRevision == requestedRevision)
        drawnRevision = requestedRevision = session->revision();
    if (change == GraphSession::Change::Structure) {
        compiler.request(generation, session->revision(), session->document().graph,
                         session->library(), view.name);
        requestedRevision = session->revision();
    }
}

void GraphPluginState::applyPublishedValues() {
    auto properties = sg::materialProperties(session->document().graph);
    for (const sg::SlotRef& slot : session->lastValueSlots()) {
        for (const auto& p : properties) {
            if (!(p.slot == slot)) continue;
            std::vector<double> numbers = numbersOf(p.value);
            if (numbers.empty()) continue;
            if (p.kind == sg::PropertyKind::Float || p.kind == sg::PropertyKind::Range) {
                material->setFloat(p.name, static_cast<float>(numbers[0]));
            } else if (p.kind == sg::PropertyKind::Color || p.kind == sg::PropertyKind::Vector) {
                numbers.resize(4, p.kind == sg::PropertyKind::Color ? 1.0 : 0.0);
                material->setVector(p.name,
                                    glm::vec4(numbers[0], numbers[1], numbers[2], numbers[3]));
            }
        }
    }
}

void GraphPluginState::applyBuild(EditorContext& e, GraphBuild build) {
    if (build.generation != generation) return;  // of a graph opened before this one
    // The cost color and the variant list stay those of the last counted build until this
    // one's counts come (applyCounts), rather than flicker to unknown after every edit.
    if (build.counted) {
        view.cost = build.cost;
        view.variants = build.variants;
    }
    view.diagnostics = build.problems;
    view.code = build.effect.text;
    if (build.ok() && material && material->effect) {
        // The object draws the new shader from the next frame; a build with errors never
        // reaches the assets, so the last good one keeps drawing.
        auto effect = std::make_shared<sg::CompiledEffect>(build.effect);
        auto graph = std::make_shared<sg::Graph>(build.graph);
        e.assets.generatedEffect(
            material->effect->path, build.effect.text,
            [effect, graph](Diagnostic& d) {
                sg::Diagnostic node = nodeDiagnostic(d, *effect, *graph);
                if (node.node != sg::kNoNode) d.message = node.message;
            },
            build.compiled, build.parsed);
        applyTextures(e, *material, build.effect, session->file());
        drawnRevision = build.revision;
        drawnSince = std::chrono::steady_clock::now();
    }
    lastBuild = std::move(build);
}

void GraphPluginState::applyCounts(const GraphCounts& counts) {
    if (!lastBuild || counts.generation != lastBuild->generation ||
        counts.revision != lastBuild->revision)
        return;  // of a build already replaced
    GraphCompiler::apply(*lastBuild, counts);
    view.cost = counts.cost;
    view.variants = counts.variants;
}

}  // namespace loom::plugin
