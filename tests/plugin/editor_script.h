#pragma once
// The editor driven as a user drives it, for the editor tests (editor_graph_test.cpp,
// editor_preview_test.cpp): a Script of steps fed to the editor's own input layer
// (EditorOptions::script) each frame, in its real window under Xvfb, and what the steps read
// of the scene view.
#include <gtest/gtest.h>
#include <imgui.h>

#include <GLFW/glfw3.h>

#include <deque>
#include <functional>
#include <memory>

#include <engine/editor.h>
#include <plugin/graph_editor.h>
#include <plugin/graph_plugin.h>
#include <plugin/graph_session.h>

#include "../engine/render_support.h"

namespace loom::test {

namespace fs = std::filesystem;

// A copy of content/ to edit: the test saves graph materials as the editor always does.
inline fs::path contentCopy(const std::string& name = "editor-content") {
    fs::path dir = scratchDir(name);
    fs::copy(sourcePath("content"), dir / "content", fs::copy_options::recursive);
    return dir / "content";
}

// The mean colour (0..255 per channel) of a square of the scene view around window pixel `at`.
inline glm::vec3 meanColor(EditorContext& e, glm::vec2 at, int half) {
    Image image = e.sceneView->readPixels();
    glm::vec2 local = at - e.viewOrigin;
    glm::vec3 sum(0.0f);
    int n = 0;
    for (int y = int(local.y) - half; y <= int(local.y) + half; ++y)
        for (int x = int(local.x) - half; x <= int(local.x) + half; ++x) {
            if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
            glm::u8vec4 p = pixel(image, x, y);
            sum += glm::vec3(p.r, p.g, p.b);
            ++n;
        }
    return n ? sum / float(n) : sum;
}

inline glm::vec2 toGlm(ImVec2 v) {
    return {v.x, v.y};
}

// Steps run one after the other; a step returns true when it is done.
struct Script {
    using Step = std::function<bool(EditorContext&, EditorInput&)>;
    std::deque<Step> steps;
    int frames = 0, limit = 600;       // llvmpipe draws this scene at a few frames per second
    EditorContext* context = nullptr;  // while it runs
    bool run(EditorContext& e, EditorInput& in) {
        context = &e;
        ++frames;
        if (frames > limit) {
            auto* plugin = plugin::GraphEditorPlugin::instance();
            ADD_FAILURE() << "the script did not finish; " << steps.size()
                          << " steps left; selection " << e.selection << ", session "
                          << (plugin && plugin->session()) << ", drawn "
                          << (plugin ? plugin->drawnRevision() : 0) << " of "
                          << (plugin && plugin->session() ? plugin->session()->revision() : 0)
                          << (plugin && plugin->session() && plugin->session()->canUndo()
                                  ? "; last edit: " + plugin->session()->undoText()
                                  : std::string())
                          << (plugin ? "; previews up to date: " +
                                           std::to_string(plugin->previewsUpToDate())
                                     : std::string());
            return false;
        }
        while (!steps.empty() && steps.front()(e, in)) steps.pop_front();
        return !steps.empty();
    }
    void then(Step step) { steps.push_back(std::move(step)); }
    void wait(int n) {
        auto left = std::make_shared<int>(n);
        then([left](EditorContext&, EditorInput&) { return (*left)-- <= 0; });
    }
    void move(std::function<glm::vec2()> where) {
        then([where](EditorContext&, EditorInput& in) {
            in.mouse = where();
            return true;
        });
        wait(1);
    }
    void click(std::function<glm::vec2()> where, int button = 0) {
        move(where);
        then([button](EditorContext&, EditorInput& in) {
            in.buttons[button] = true;
            return true;
        });
        wait(1);
        then([button](EditorContext&, EditorInput& in) {
            in.buttons[button] = false;
            return true;
        });
        wait(1);
    }
    void drag(std::function<glm::vec2()> from, std::function<glm::vec2()> to) {
        move(from);
        then([](EditorContext&, EditorInput& in) {
            in.buttons[0] = true;
            return true;
        });
        wait(1);
        auto target = std::make_shared<glm::vec2>();
        auto start = std::make_shared<glm::vec2>();
        then([from, to, target, start](EditorContext&, EditorInput&) {
            *start = from();
            *target = to();
            return true;
        });
        for (int i = 1; i <= 4; ++i) {
            then([i, target, start](EditorContext&, EditorInput& in) {
                in.mouse = *start + (*target - *start) * (float(i) / 4.0f);
                return true;
            });
            wait(1);
        }
        then([](EditorContext&, EditorInput& in) {
            in.buttons[0] = false;
            return true;
        });
        wait(1);
    }
    // Where the widget `label` was last drawn (EditorContext::widgets); the editor's context
    // is the one the script runs in.
    glm::vec2 widget(const std::string& label) const {
        auto it = context->widgets.find(label);
        if (it == context->widgets.end()) ADD_FAILURE() << "no widget " << label;
        return it == context->widgets.end() ? glm::vec2(0.0f) : it->second;
    }
    // A click (button 0) or right-click (1) on an editor widget by its label
    // (EditorContext::widgets), once it is drawn.
    void press(const std::string& label, int button) {
        then([label](EditorContext& e, EditorInput& in) {
            auto it = e.widgets.find(label);
            if (it == e.widgets.end()) return false;
            in.mouse = it->second;
            return true;
        });
        wait(1);
        then([button](EditorContext&, EditorInput& in) { return in.buttons[button] = true; });
        wait(1);
        then([button](EditorContext&, EditorInput& in) { return !(in.buttons[button] = false); });
        wait(2);
    }
    void keys(std::vector<int> held, bool ctrl, bool shift = false) {
        then([held, ctrl, shift](EditorContext&, EditorInput& in) {
            in.keys = held;
            in.ctrl = ctrl;
            in.shift = shift;
            return true;
        });
        wait(1);
        then([](EditorContext&, EditorInput& in) {
            in.keys.clear();
            in.ctrl = in.shift = false;
            return true;
        });
        wait(1);
    }
    // The asset browser's Rename on `item` (right-click, Rename), its name typed over with
    // `name`, Enter.
    void renameAsset(const std::string& item, const std::string& name) {
        press("asset:" + item, 1);
        press("Rename asset", 0);
        then([](EditorContext&, EditorInput& in) {
            in.keys = {GLFW_KEY_A};
            in.ctrl = true;  // all of the name, to type over it
            return true;
        });
        wait(1);
        then([name](EditorContext&, EditorInput& in) {
            in.keys.clear();
            in.ctrl = false;
            in.text = name;
            return true;
        });
        wait(1);
        keys({GLFW_KEY_ENTER}, false);
        wait(3);
    }
    // The asset browser's search field, its text typed over with `text`.
    void search(const std::string& text) {
        press("asset search", 0);
        keys({GLFW_KEY_A}, true);
        then([text](EditorContext&, EditorInput& in) { return in.text = text, true; });
        wait(3);
    }
    // Until the scene view draws the graph the session holds now (and one more frame).
    void waitForShader() {
        then([](EditorContext&, EditorInput&) {
            auto* plugin = plugin::GraphEditorPlugin::instance();
            return plugin && plugin->upToDate();
        });
        wait(2);
    }
};

// Runs the editor on one of `content`'s scenes (the entrance by default) with the script's input,
// until it is done.
inline int runScript(const fs::path& content, Script& s, int width, int height,
                     const std::string& select = "", const std::string& browse = "",
                     const std::string& scene = "entrance.gltf") {
    EditorOptions o;
    o.scene = (content / "scenes" / scene).string();
    o.select = select;
    o.browse = browse;
    o.width = width;
    o.height = height;
    o.script = [&s](EditorContext& e, EditorInput& in, int) { return s.run(e, in); };
    return runEditor(o);
}

}  // namespace loom::test
