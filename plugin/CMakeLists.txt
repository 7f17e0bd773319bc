# The shader graph plugin: the one place that knows both the engine and the shader graph
# (docs/architecture.md). It registers the "graph" importer for graph materials, and holds the
# graph editor (an ImGui widget over a GraphSession) and the editor plugin around it: the build
# worker, previews, saving, the panel and the inspector section. ImGui is a public dependency:
# graph_editor.h takes ImVec2 and ImTextureID (graph_plugin.h, the host's header, does not).
loom_library(shadergraph_plugin
    SOURCES
        src/graph_materials.cpp
        src/graph_compiler.cpp
        src/graph_plugin.cpp
        src/graph_plugin_save.cpp
        src/graph_plugin_previews.cpp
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
        engine
        shadergraph
        PkgConfig::IMGUI
)
