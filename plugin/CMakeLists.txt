# The shader graph plugin: the one place that knows both the engine and the shader graph
# (DESIGN.md §2). It registers the "graph" importer for graph materials.
loom_library(shadergraph_plugin
    SOURCES
        src/graph_materials.cpp
    PUBLIC_DEPS
        engine
        shadergraph
)
