# effects: effect files, keywords and variants (glslang in-process), materials and the asset
# cache with its importers and hot reload. No GL.
find_package(glslang REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)
loom_library(loom_effects EXPORT_NAME effects
    SOURCES
        src/effect_parser.cpp
        src/effect_statements.cpp
        src/keywords.cpp
        src/variant_compiler.cpp
        src/material_asset.cpp
        src/material_instance.cpp
        src/assets.cpp
    PUBLIC_DEPS
        loom_core
    PRIVATE_DEPS
        glslang::glslang
        glslang::SPIRV
        glslang::glslang-default-resource-limits
        SPIRV-Tools-opt
)
