# renderer: the GL context (a GLFW window or EGL offscreen), the GPU cache, the forward
# renderer with its shadow maps, behaviours and play mode. The only target that calls GL.
find_package(PkgConfig REQUIRED)
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET GLOBAL epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET GLOBAL egl)
loom_library(loom_renderer EXPORT_NAME renderer
    SOURCES
        src/gl_context.cpp
        src/gpu.cpp
        src/input.cpp
        src/renderer.cpp
        src/shadow_maps.cpp
        src/renderer_shadows.cpp
        src/renderer_bounds.cpp
        src/behaviour.cpp
    PUBLIC_DEPS
        loom_scene
    PRIVATE_DEPS
        PkgConfig::EPOXY
        PkgConfig::EGL
        glfw
)
