# The shader graph plugin: the one place that knows both the engine and the shader graph
# (docs/architecture.md), in two targets:
#   graph         the "graph" importer for .mat files: what a game drawing graph materials links
#   graph_editor  the graph editor (an ImGui widget over a GraphSession) and the editor plugin
#                 around it: the build worker, previews, saving, the panel, the inspector section
add_subdirectory(graph)
if(NOT LOOM_RUNTIME_ONLY)
    add_subdirectory(graph_editor)
endif()
