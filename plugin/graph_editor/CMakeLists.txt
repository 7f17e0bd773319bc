# graph_editor: the graph editor panel and the editor plugin (registerGraphEditor). ImGui is a
# public dependency: graph_editor.h takes ImVec2 and ImTextureID (graph_plugin.h, the host's
# header, does not).
loom_library(loom_graph_editor EXPORT_NAME graph_editor
    SOURCES
        src/graph_compiler.cpp
        src/graph_plugin.cpp
        src/graph_plugin_save.cpp
        src/graph_plugin_previews.cpp
        src/graph_plugin_onobject.cpp
        src/graph_preview.cpp
        src/graph_plugin_panel.cpp
        src/graph_plugin_inspector.cpp
        src/graph_session.cpp
        src/graph_clipboard.cpp
        src/graph_editor.cpp
        src/graph_editor_geometry.cpp
        src/graph_editor_draw.cpp
        src/graph_editor_input.cpp
        src/graph_editor_menus.cpp
    PUBLIC_DEPS
        loom_editor
        loom_graph
        PkgConfig::IMGUI
)
