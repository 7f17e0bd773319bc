#pragma once
// The keyboard of a window, read once a frame: what game code asks (Unity's Input.GetKey and
// GetKeyDown). Offscreen there is no keyboard: nothing is ever held.
//
//     loom::Input input(gpu);
//     while (gpu.pollEvents()) {
//         input.update();
//         if (input.pressed(loom::Key::Escape)) break;
//         if (input.pressed(loom::Key::S)) loom::setGlobalKeyword("SHADOW", !shadows);
//     }
#include <array>
#include <cstddef>

namespace loom {

class GpuContext;

// clang-format off
enum class Key {
    A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z,
    Digit0, Digit1, Digit2, Digit3, Digit4, Digit5, Digit6, Digit7, Digit8, Digit9,
    Space, Enter, Escape, Tab, Left, Right, Up, Down,
    Count
};
// clang-format on

class Input {
public:
    // A key pressed and let go between two updates (a tap shorter than a frame) still counts
    // as pressed at the next update: the window's keys are sticky (GLFW_STICKY_KEYS).
    explicit Input(const GpuContext& gpu);

    void update();                // reads every key; call once a frame, after pollEvents
    bool held(Key key) const;     // down now
    bool pressed(Key key) const;  // went down since the update before

private:
    const GpuContext& mGpu;
    std::array<bool, std::size_t(Key::Count)> mNow{}, mBefore{};
};

}  // namespace loom
