# editor: the ImGui shell with its plugin API, the asset browser, thumbnails, gizmos, and the
# truth view (the renderer's shadows against the reference's: it knows both).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
loom_library(loom_editor EXPORT_NAME editor
    SOURCES
        src/editor.cpp
        src/editor_actions.cpp
        src/editor_browser.cpp
        src/editor_asset_files.cpp
        src/thumbnails.cpp
        src/editor_layout.cpp
        src/editor_panels.cpp
        src/editor_gizmos.cpp
        src/editor_materials.cpp
        src/editor_instances.cpp
        src/editor_truth.cpp
        src/truth_view.cpp
    PUBLIC_DEPS
        loom_renderer
        loom_reference
    PRIVATE_DEPS
        PkgConfig::IMGUI
        glfw
)
