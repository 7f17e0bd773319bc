// The keyboard of a window (engine/input.h): GLFW's key state, once a frame.
#include "engine/input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/gpu.h"

namespace loom {

// GLFW's code for each Key, in the enum's order.
static int glfwKey(Key key) {
    int k = int(key);
    if (key <= Key::Z) return GLFW_KEY_A + k;
    if (key <= Key::Digit9) return GLFW_KEY_0 + (k - int(Key::Digit0));
    static const int kOthers[] = {GLFW_KEY_SPACE, GLFW_KEY_ENTER, GLFW_KEY_ESCAPE, GLFW_KEY_TAB,
                                  GLFW_KEY_LEFT,  GLFW_KEY_RIGHT, GLFW_KEY_UP,     GLFW_KEY_DOWN};
    return kOthers[k - int(Key::Space)];
}

Input::Input(const GpuContext& gpu) : mGpu(gpu) {
    if (mGpu.window()) glfwSetInputMode(mGpu.window(), GLFW_STICKY_KEYS, GLFW_TRUE);
}

void Input::update() {
    mBefore = mNow;
    GLFWwindow* window = mGpu.window();
    for (size_t k = 0; k < mNow.size(); ++k)
        mNow[k] = window && glfwGetKey(window, glfwKey(Key(k))) == GLFW_PRESS;
}

bool Input::held(Key key) const {
    return mNow[size_t(key)];
}

bool Input::pressed(Key key) const {
    return mNow[size_t(key)] && !mBefore[size_t(key)];
}

}  // namespace loom
