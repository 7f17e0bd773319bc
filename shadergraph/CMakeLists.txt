# The shader graph library: plain C++, no GL, no ImGui, no engine (DESIGN.md §2).
loom_library(shadergraph
    SOURCES
        src/placeholder.cpp
    PUBLIC_DEPS
        nlohmann_json::nlohmann_json
)
