# graph: graph materials for the engine (registerGraphMaterials). No GL, no ImGui.
loom_library(loom_graph EXPORT_NAME graph
    SOURCES
        src/graph_materials.cpp
    PUBLIC_DEPS
        loom_effects
        shadergraph
)
