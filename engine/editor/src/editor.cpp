// The editor shell: a GLFW window with Dear ImGui panels around the real renderer.
#include "engine/editor.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/project.h"
#include "engine/startup.h"

#include "editor_internal.h"

namespace loom {

void EditorContext::message(const std::string& text) {
    log.push_back(
        makeDiagnostic(DiagnosticCode::EditorMessage, Severity::Note, "", "", 0, 0, text));
}

glm::vec3 EulerAngles::degrees(NodeId node, const glm::quat& rotation) {
    if (node != mNode || rotation != mRotation) {
        mNode = node;
        mRotation = rotation;
        mDegrees = glm::degrees(glm::eulerAngles(rotation));
    }
    return mDegrees;
}

glm::quat EulerAngles::set(glm::vec3 degrees) {
    mDegrees = degrees;
    mRotation = glm::quat(glm::radians(degrees));
    return mRotation;
}

static std::vector<EditorPluginFactory>& pluginFactories() {
    static std::vector<EditorPluginFactory> factories;
    return factories;
}
void registerEditorPlugin(EditorPluginFactory factory) {
    pluginFactories().push_back(std::move(factory));
}

using namespace editor;  // the state and the panels the main loop draws (editor_internal.h)

// [SECTION] Key taps shorter than a frame
// ImGui 1.86 reads the keys as held-down state once per frame, so a key pressed and released
// between two frames was never seen: a quick tap of Enter did not commit a field, Ctrl+Z or
// Ctrl+S did nothing (on llvmpipe the editor draws 10-25 frames a second, and a tap lasts
// 30-100 ms). The editor's key callback holds releases back until a frame has seen the keys
// pressed before them, as ImGui 1.87's event queue does.
namespace {
struct HeldRelease {
    int key, scancode, mods;
};
bool gUnseenPress = false;  // a key was pressed since the last ImGui::NewFrame
std::vector<HeldRelease> gHeldReleases;

void keyCallback(GLFWwindow* window, int key, int scancode, int action, int mods) {
    // While any press is unseen, every release waits, so that a chord keeps its order: in a
    // quick Ctrl+S, Ctrl may be seen in one frame and S pressed and Ctrl released before the
    // next, which must still see Ctrl down with S.
    if (action == GLFW_RELEASE && gUnseenPress) {
        gHeldReleases.push_back({key, scancode, mods});
        return;
    }
    if (action == GLFW_PRESS) gUnseenPress = true;
    ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

// At the end of a frame: it has seen every key pressed so far (events come only from
// glfwPollEvents, at the start of the next).
void releaseHeldKeys(GLFWwindow* window) {
    gUnseenPress = false;
    std::vector<HeldRelease> held;
    held.swap(gHeldReleases);
    for (const HeldRelease& r : held)
        ImGui_ImplGlfw_KeyCallback(window, r.key, r.scancode, GLFW_RELEASE, r.mods);
}
}  // namespace

// [SECTION] Main loop
// A script's input replaces what GLFW reported this frame.
static void applyInput(const EditorInput& input) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(input.mouse.x, input.mouse.y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.buttons[b];
    io.MouseWheel += input.wheel;
    io.KeyCtrl = input.ctrl;
    io.KeyShift = input.shift;
    for (bool& down : io.KeysDown) down = false;
    for (int key : input.keys)
        if (key >= 0 && key < int(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[key] = true;
    if (!input.text.empty()) io.AddInputCharactersUTF8(input.text.c_str());
}

// Reads the scene, its materials and textures (no GL: a fast start does it on a thread while
// the window opens).
static std::unique_ptr<Scene> readScene(AssetCache& assets, const std::string& path,
                                        std::vector<Diagnostic>& problems) {
    startup::Timed timed(startup::Part::Scene);
    return loadGltfScene(path, assets, problems);
}

// Makes what works on the scene read: renderer, Play mode, the plugins and the context they
// see, the orbit camera. A scene with errors opens all the same, its problems in the Problems
// panel (as Unity and Godot open one); false when nothing could be read.
static bool openScene(EditorState& s, const std::vector<Diagnostic>& problems, bool fast) {
    s.fastStart = fast;
    for (const Diagnostic& d : problems) std::cerr << d.format() << '\n';
    if (!s.scene) return false;
    s.renderer = std::make_unique<Renderer>(s.assets);
    s.renderer->buildInBackground = fast;
    s.play = std::make_unique<PlayMode>(*s.scene);
    s.context = std::make_unique<EditorContext>(EditorContext{*s.scene, s.assets, *s.renderer});
    s.context->log = problems;
    for (auto& make : pluginFactories()) s.plugins.push_back(make());
    s.camera.frame(*s.scene);
    s.history = std::make_unique<SceneHistory>(*s.scene);
    return true;
}

// A script's input is the only input (EditorOptions::script): the window's focus is not
// passed on either. When another window takes the focus (tests run editors side by side on
// one X server), ImGui 1.86 clears every key held at its next frame, and a scripted Ctrl+Z
// in that frame was lost.
static void startImGui(GLFWwindow* window, bool scripted) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    glfwSetKeyCallback(window, keyCallback);  // in place of the backend's, which it calls
    if (scripted) glfwSetWindowFocusCallback(window, nullptr);
    gUnseenPress = false;
    gHeldReleases.clear();
    ImGui_ImplOpenGL3_Init("#version 450");
}

static void stopImGui() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

// --play, --select, --browse and --open: as if the user pressed Play, clicked the node, the
// folder, and double-clicked the file.
static void applyStartOptions(EditorState& s, const EditorOptions& o) {
    if (o.startPlaying) setPlaying(s, true);
    s.context->truthView = o.truthView;
    s.browser.folder = o.browse;
    if (!o.select.empty()) {
        NodeId node = s.scene->find(o.select);
        if (node == kNoNode)
            std::cerr << "loom edit: no node named '" << o.select << "'\n";
        else
            select(s, node);
    }
    if (o.open.empty()) return;
    bool opened = false;
    for (auto& p : s.plugins) opened = opened || p->openAsset(*s.context, o.open);
    if (!opened) std::cerr << "loom edit: no plugin opens '" << o.open << "'\n";
}

// Time goes on for Play mode's behaviours, the plugins and the shaders' loom_Time.
static void advanceTime(EditorState& s, float dt) {
    s.play->update(dt);
    for (auto& p : s.plugins) p->onFrame(*s.context, dt);
    if (s.play->playing()) s.renderer->time = s.play->time();
}

// Builds this frame's UI, with the script's input in place of the user's when there is a
// script; false when the script has finished.
static bool buildUi(EditorState& s, const EditorOptions& o, EditorInput& input, int frame,
                    int width, int height) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    bool scriptGoesOn = true;
    if (o.script) {
        input.wheel = 0.0f;
        input.text.clear();
        scriptGoesOn = o.script(*s.context, input, frame);
        applyInput(input);
    }
    ImGui::NewFrame();
    s.context->widgets.clear();
    drawLayout(s, width, height);
    for (auto& p : s.plugins) p->drawOverlay(*s.context);
    handleShortcuts(s);
    drawQuitPrompt(s);
    std::vector<std::function<void()>> edits;
    edits.swap(s.afterUi);
    for (const auto& edit : edits) edit();
    if (!ImGui::IsAnyItemActive() && !s.gizmo.dragging()) recordStep(s, s.stepName);
    updateTitle(s);
    ImGui::Render();
    return scriptGoesOn;
}

// Draws the UI built into the window's back buffer.
static void drawUi(int width, int height) {
    bindWindowForUi(width, height, {0.1f, 0.1f, 0.11f, 1.0f});
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

static void writeScreenshot(const std::string& path, int width, int height) {
    RenderTarget window;
    window.resize(width, height);
    writePng(path, window.readPixels());
}

// The start-up's moments and parts (engine/startup.h) as one JSON object, for `loom bench
// open`: first_frame_ms, final_ms (the first frame with every program built), frames, marks,
// parts.
static void writeStartupReport(const std::string& path, int frames, const std::string& error) {
    nlohmann::json marks = nlohmann::json::array(), parts = nlohmann::json::object();
    double first = 0.0, last = 0.0;
    for (const auto& [name, ms] : startup::marks()) {
        marks.push_back({name, ms});
        if (name == "first frame") first = ms;
        if (name == "final frame") last = ms;
        if (name == "main") parts["process"] = ms;  // exec, dynamic linking, static set-up
    }
    for (int p = 0; p < int(startup::Part::Count); ++p)
        parts[startup::partName(startup::Part(p))] = startup::total(startup::Part(p));
    nlohmann::json report = {{"first_frame_ms", first}, {"final_ms", last}, {"frames", frames},
                             {"error", error},          {"marks", marks},   {"parts", parts}};
    std::ofstream(path) << report.dump() << '\n';
}

// Opens the scene at `path` in place of the one open (EditorState::sceneToOpen), as Unity
// does: Play stops, the plugins, the renderer, the history and the selection start afresh on
// it; the asset cache (materials, textures) and the browser stay. A scene that cannot be read
// leaves the open one as it was, its problems in the Problems panel.
static void switchScene(EditorState& s, const std::string& path) {
    std::vector<Diagnostic> problems;
    std::unique_ptr<Scene> scene = readScene(s.assets, path, problems);
    if (!scene) {
        s.context->log.insert(s.context->log.end(), problems.begin(), problems.end());
        s.context->message("cannot open " + path + "; " + s.scene->path + " stays open");
        return;
    }
    setPlaying(s, false);
    s.plugins.clear();  // they hold the context and the scene
    s.history.reset();
    s.context.reset();
    s.play.reset();
    s.renderer.reset();
    s.scene = std::move(scene);
    s.gizmo = {};
    s.dropTarget = s.dropShown = {};
    s.truth.reset();  // its reference holds the old scene's triangles
    s.truthOverlay.reset();
    s.stepName = "Edit";
    if (projectRootOf(path) != s.browser.root) s.browser = BrowserState{};
    openScene(s, problems, s.fastStart);
    s.context->message("opened " + path);
}

// Frame after frame until the window closes, `frames` are drawn or the script has finished.
static void runFrames(GpuContext& gpu, EditorState& s, const EditorOptions& o) {
    EditorInput input;
    auto last = std::chrono::steady_clock::now();
    for (int frame = 0; !s.quit; ++frame) {
        glfwPollEvents();
        if (s.openSceneNow) {
            s.openSceneNow = false;
            switchScene(s, s.sceneToOpen);
            s.sceneToOpen.clear();
        }
        if (glfwWindowShouldClose(gpu.window())) {
            glfwSetWindowShouldClose(gpu.window(), GLFW_FALSE);
            bool ask = s.context->sceneUnsaved && !o.script && o.frames == 0;
            if (!ask) break;
            s.askToQuit = true;
        }
        auto now = std::chrono::steady_clock::now();
        advanceTime(s, std::chrono::duration<float>(now - last).count());
        last = now;
        int w = 0, h = 0;
        gpu.framebufferSize(w, h);
        s.sceneViewDrawn = false;
        bool scriptGoesOn = buildUi(s, o, input, frame, w, h);
        releaseHeldKeys(gpu.window());
        drawUi(w, h);
        // A screenshot shows the scene as it is, not its placeholders: the frames go on until
        // nothing is pending (a fast start).
        bool placeholders =
            s.context->sceneStats.pending > 0 && !o.screenshot.empty() && frame < o.frames + 3000;
        bool lastFrame = (o.frames > 0 && frame + 1 >= o.frames && !placeholders) || !scriptGoesOn;
        if (lastFrame && !o.screenshot.empty()) writeScreenshot(o.screenshot, w, h);
        gpu.swapBuffers();
        if (frame == 0) startup::mark("first frame");
        bool building = s.context->sceneStats.pending > 0;
        if (!o.startupReport.empty() && (s.sceneViewDrawn && !building)) {
            startup::mark("final frame");
            writeStartupReport(o.startupReport, frame + 1, "");
            break;
        }
        if (!o.startupReport.empty() && frame >= 3000) {  // not a start: say so, do not hang
            writeStartupReport(o.startupReport, frame + 1,
                               s.sceneViewDrawn ? "programs still pending after 3000 frames"
                                                : "the window is too small for the scene view");
            s.quit = true;
        }
        if (lastFrame) break;
        // While programs build, the next frame waits for one to arrive (at most 100 ms, so
        // that the window still answers): a frame drawn meanwhile shows nothing new and takes
        // the cores the builds need.
        if (building) s.renderer->waitForPrograms(std::chrono::milliseconds(100));
    }
}

int runEditor(const EditorOptions& o) {
    startup::mark("editor");
    std::unique_ptr<GpuContext> gpu;  // outlives the state, whose GL objects go first
    EditorState s;
    std::vector<Diagnostic> problems;
    std::future<std::unique_ptr<Scene>> reading;  // a fast start reads while the window opens
    if (o.startFast)
        reading =
            std::async(std::launch::async, [&] { return readScene(s.assets, o.scene, problems); });
    std::string error;
    {
        startup::Timed timed(startup::Part::Window);
        gpu = GpuContext::createWindow(o.width, o.height, "Loom editor - " + o.scene, error,
                                       o.fitScreen);
    }
    startup::mark("window");
    if (!gpu) {
        std::cerr << "loom edit: " << error << '\n';
        return 1;
    }
    s.window = gpu->window();
    s.scene = reading.valid() ? reading.get() : readScene(s.assets, o.scene, problems);
    startup::mark("scene read");
    if (!openScene(s, problems, o.startFast)) return 1;
    startup::mark("scene opened");
    startImGui(gpu->window(), bool(o.script));
    applyStartOptions(s, o);
    startup::mark("ui ready");
    runFrames(*gpu, s, o);
    stopImGui();
    return 0;
}

}  // namespace loom
