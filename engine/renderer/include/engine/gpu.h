#pragma once
// The GL device: an OpenGL 4.5 core context, offscreen (EGL surfaceless, for tools and
// tests: no X server needed) or in a window (GLFW), and render targets. GL calls stay in the
// renderer target (engine/renderer); every other target draws through this header and
// renderer.h (docs/contributing.md, habit 4).
//
//     std::string error;
//     auto gpu = loom::GpuContext::createOffscreen(error);
//     if (!gpu) { std::cerr << error; return 1; }
//     loom::RenderTarget target(512, 512);
#include <memory>
#include <string>

#include "engine/image.h"

struct GLFWwindow;

namespace loom {

class GpuContext {
public:
    static std::unique_ptr<GpuContext> createOffscreen(std::string& error);
    // `fitScreen`: a size larger than the primary monitor's work area shrinks to it and the
    // window opens maximized, so that no panel starts off the screen.
    static std::unique_ptr<GpuContext> createWindow(int width, int height, const std::string& title,
                                                    std::string& error, bool fitScreen = false);
    ~GpuContext();
    GpuContext(const GpuContext&) = delete;
    GpuContext& operator=(const GpuContext&) = delete;

    GLFWwindow* window() const { return mWindow; }  // nullptr offscreen
    std::string renderer() const;                   // "llvmpipe (LLVM 15.0.6, 256 bits)"
    void framebufferSize(int& width, int& height) const;
    void swapBuffers();
    // Handles the window's events (keys, resizing, closing); false once the user closed it.
    // Offscreen: nothing to handle, always true.
    bool pollEvents();

private:
    GpuContext() = default;
    GLFWwindow* mWindow = nullptr;
    void* mEglDisplay = nullptr;
    void* mEglContext = nullptr;
};

// An sRGB color + depth framebuffer. `RenderTarget()` without a size is the window's.
class RenderTarget {
public:
    RenderTarget() = default;
    RenderTarget(int width, int height);
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    void resize(int width, int height);  // for the window target: just records the size
    int width() const { return mWidth; }
    int height() const { return mHeight; }
    unsigned framebuffer() const { return mFbo; }
    Image readPixels() const;  // rows top to bottom, sRGB-encoded bytes
    // The color as a plain RGBA8 texture (a view of the sRGB one: sampling it gives the stored
    // bytes), for showing the image in a UI that draws without sRGB conversion.
    unsigned displayTexture();

private:
    void release();
    bool mOffscreen = false;
    int mWidth = 0, mHeight = 0;
    unsigned mFbo = 0, mColor = 0, mDepth = 0, mDisplay = 0;
};

// An RGBA8 texture made from an image, for a UI to show (the editor's thumbnails). Lives in
// the context that made it.
class UiTexture {
public:
    UiTexture() = default;
    ~UiTexture();
    UiTexture(const UiTexture&) = delete;
    UiTexture& operator=(const UiTexture&) = delete;

    // The first call fixes the size; later ones, of that size, replace the pixels.
    void set(const Image& image);
    unsigned id() const { return mId; }  // 0 until set

private:
    unsigned mId = 0;
};

// The pixels of a texture of this context (a UiTexture's, a displayTexture()), RGBA8, rows as
// GL stores them: for tests and tools that check what a UI shows.
Image readTexture(unsigned texture);

// The window's framebuffer, for a UI that draws after the scene: bound, without sRGB encoding
// (ImGui's colours are already encoded). With a size, also the viewport, cleared to `clear`.
void bindWindowForUi();
void bindWindowForUi(int width, int height, const float (&clear)[4]);

// Waits until the GPU has done every command given so far (for timing a frame).
void finishGpu();

}  // namespace loom
