#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "engine/gpu.h"

namespace loom {

// [SECTION] Contexts
static bool hasEglExtension(EGLDisplay display, const char* name) {
    const char* all = eglQueryString(display, EGL_EXTENSIONS);
    return all && std::strstr(all, name);
}

std::unique_ptr<GpuContext> GpuContext::createOffscreen(std::string& error) {
    EGLDisplay display = EGL_NO_DISPLAY;
    if (hasEglExtension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
        display =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
        error = "cannot open an EGL display for offscreen rendering (is Mesa installed?)";
        return nullptr;
    }
    eglBindAPI(EGL_OPENGL_API);
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 4,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 5,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT ||
        !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        error = "cannot create an OpenGL 4.5 core context through EGL (surfaceless)";
        eglTerminate(display);
        return nullptr;
    }
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);  // filter across cube faces: no seams
    std::unique_ptr<GpuContext> gpu(new GpuContext());
    gpu->mEglDisplay = display;
    gpu->mEglContext = context;
    return gpu;
}

// GLFW's description of its last error ("X11: Failed to open display :91"), for the message.
static std::string gGlfwError;
static void keepGlfwError(int, const char* description) {
    gGlfwError = description ? description : "";
}
static std::string glfwReason() {
    return gGlfwError.empty() ? std::string() : " (GLFW: " + gGlfwError + ")";
}

std::unique_ptr<GpuContext> GpuContext::createWindow(int width, int height,
                                                     const std::string& title, std::string& error,
                                                     bool fitScreen) {
    gGlfwError.clear();
    glfwSetErrorCallback(keepGlfwError);
    if (!glfwInit()) {
        const char* display = std::getenv("DISPLAY");
        error = display && *display
                    ? "cannot open the X display " + std::string(display) + glfwReason()
                    : "cannot initialise GLFW: no DISPLAY is set (use `loom render`, or Xvfb)" +
                          glfwReason();
        return nullptr;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    int areaX = 0, areaY = 0, areaW = 0, areaH = 0;
    if (GLFWmonitor* monitor = fitScreen ? glfwGetPrimaryMonitor() : nullptr)
        glfwGetMonitorWorkarea(monitor, &areaX, &areaY, &areaW, &areaH);
    bool fit = areaW > 0 && areaH > 0 && (width > areaW || height > areaH);
    if (fit) {
        width = std::min(width, areaW);
        height = std::min(height, areaH);
    }
    glfwWindowHint(GLFW_MAXIMIZED, fit ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window) {
        error = "cannot open a window with an OpenGL 4.5 core context" + glfwReason();
        glfwTerminate();
        return nullptr;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    std::unique_ptr<GpuContext> gpu(new GpuContext());
    gpu->mWindow = window;
    return gpu;
}

GpuContext::~GpuContext() {
    if (mWindow) {
        glfwDestroyWindow(mWindow);
        glfwTerminate();
    }
    if (mEglDisplay) {
        eglMakeCurrent(mEglDisplay, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(mEglDisplay, mEglContext);
        eglTerminate(mEglDisplay);
    }
}

std::string GpuContext::renderer() const {
    const char* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? name : "unknown";
}

void GpuContext::framebufferSize(int& width, int& height) const {
    width = height = 0;
    if (mWindow) glfwGetFramebufferSize(mWindow, &width, &height);
}

void GpuContext::swapBuffers() {
    if (mWindow) glfwSwapBuffers(mWindow);
}

bool GpuContext::pollEvents() {
    if (!mWindow) return true;
    glfwPollEvents();
    return !glfwWindowShouldClose(mWindow);
}

// [SECTION] Render targets
RenderTarget::RenderTarget(int width, int height) : mOffscreen(true) {
    resize(width, height);
}
RenderTarget::~RenderTarget() {
    release();
}

void RenderTarget::release() {
    if (mFbo) glDeleteFramebuffers(1, &mFbo);
    if (mColor) glDeleteTextures(1, &mColor);
    if (mDepth) glDeleteRenderbuffers(1, &mDepth);
    if (mDisplay) glDeleteTextures(1, &mDisplay);
    mFbo = mColor = mDepth = mDisplay = 0;
}

void RenderTarget::resize(int width, int height) {
    mWidth = width;
    mHeight = height;
    if (!mOffscreen) return;
    release();
    glCreateTextures(GL_TEXTURE_2D, 1, &mColor);
    glTextureStorage2D(mColor, 1, GL_SRGB8_ALPHA8, width, height);
    glCreateRenderbuffers(1, &mDepth);
    glNamedRenderbufferStorage(mDepth, GL_DEPTH24_STENCIL8, width, height);
    glCreateFramebuffers(1, &mFbo);
    glNamedFramebufferTexture(mFbo, GL_COLOR_ATTACHMENT0, mColor, 0);
    glNamedFramebufferRenderbuffer(mFbo, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, mDepth);
}

unsigned RenderTarget::displayTexture() {
    if (!mColor) return 0;
    if (!mDisplay) {
        glGenTextures(1, &mDisplay);
        glTextureView(mDisplay, GL_TEXTURE_2D, mColor, GL_RGBA8, 0, 1, 0, 1);
    }
    return mDisplay;
}

Image RenderTarget::readPixels() const {
    Image image;
    image.width = mWidth;
    image.height = mHeight;
    image.rgba.resize(size_t(mWidth) * mHeight * 4);
    std::vector<uint8_t> flipped(image.rgba.size());
    glBindFramebuffer(GL_FRAMEBUFFER, mFbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, mWidth, mHeight, GL_RGBA, GL_UNSIGNED_BYTE, flipped.data());
    size_t row = size_t(mWidth) * 4;
    for (int y = 0; y < mHeight; ++y)
        std::memcpy(&image.rgba[y * row], &flipped[(mHeight - 1 - y) * row], row);
    return image;
}

// [SECTION] For a UI
UiTexture::~UiTexture() {
    if (mId) glDeleteTextures(1, &mId);
}

void UiTexture::set(const Image& image) {
    if (!mId) {
        glCreateTextures(GL_TEXTURE_2D, 1, &mId);
        glTextureStorage2D(mId, 1, GL_RGBA8, image.width, image.height);
        glTextureParameteri(mId, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(mId, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glTextureSubImage2D(mId, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                        image.rgba.data());
}

Image readTexture(unsigned texture) {
    Image image;
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &image.width);
    glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &image.height);
    image.rgba.resize(size_t(image.width) * image.height * 4);
    glGetTextureImage(texture, 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(image.rgba.size()),
                      image.rgba.data());
    return image;
}

void bindWindowForUi() {
    glDisable(GL_FRAMEBUFFER_SRGB);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void bindWindowForUi(int width, int height, const float (&clear)[4]) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glViewport(0, 0, width, height);
    glClearColor(clear[0], clear[1], clear[2], clear[3]);
    glClear(GL_COLOR_BUFFER_BIT);
}

void finishGpu() {
    glFinish();
}

}  // namespace loom
