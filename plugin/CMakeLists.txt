# The shader graph plugin: the one place that knows both the engine and the shader graph
# (DESIGN.md §2). It registers the "graph" importer for graph materials, and holds the graph
# editor (an ImGui widget over a GraphSession). ImGui is a public dependency: graph_editor.h
# takes ImVec2 and ImTextureID.
loom_library(shadergraph_plugin
    SOURCES
        src/graph_materials.cpp
        src/graph_plugin.cpp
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
