loom_library(engine
    SOURCES
        src/diagnostics.cpp
        src/startup.cpp
        src/project.cpp
        src/content_file.cpp
        src/effect_parser.cpp
        src/image.cpp
        src/png_reader.cpp
        src/mesh.cpp
        src/scene_edit.cpp
        src/material_asset.cpp
        src/gltf_loader.cpp
        src/gltf_validate.cpp
        src/gltf_writer.cpp
        src/gltf_value_writer.cpp
        src/gltf_mesh_writer.cpp
        src/gltf_json_writer.cpp
        src/assets.cpp
        src/keywords.cpp
        src/variant_compiler.cpp
        src/gl_context.cpp
        src/gpu.cpp
        src/renderer.cpp
        src/shadow_maps.cpp
        src/renderer_shadows.cpp
        src/editor.cpp
        src/editor_actions.cpp
        src/editor_browser.cpp
        src/thumbnails.cpp
        src/editor_layout.cpp
        src/editor_panels.cpp
        src/editor_gizmos.cpp
        src/editor_materials.cpp
        src/check.cpp
        src/behaviour.cpp
        src/shadow_reference.cpp
    PUBLIC_DEPS
        glm::glm
        nlohmann_json::nlohmann_json
    PRIVATE_DEPS
        Threads::Threads
        TinyGLTF::TinyGLTF
        PNG::PNG
        ${CMAKE_DL_LIBS}
        glslang::glslang
        glslang::SPIRV
        glslang::glslang-default-resource-limits
        SPIRV-Tools-opt
        PkgConfig::EPOXY
        PkgConfig::EGL
        glfw
        embree
        PkgConfig::IMGUI
)
target_compile_definitions(engine PRIVATE LOOM_ENGINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The image module: OpenImageIO and the libraries it links, loaded the first time an image is
# read or written (src/image_module.h), so that a command that touches no image never loads
# them. It is written beside the programs (build/bin) and installed to lib/loom; where the
# engine looks for it: docs/textures.md.
add_library(loom_image_oiio MODULE image_oiio/image_oiio.cpp)
target_include_directories(loom_image_oiio PRIVATE src)
target_link_libraries(loom_image_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(loom_image_oiio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden)
loom_warnings(loom_image_oiio)
add_dependencies(engine loom_image_oiio)
target_compile_definitions(engine PRIVATE
    LOOM_IMAGE_MODULE_FILE="$<TARGET_FILE_NAME:loom_image_oiio>"
    LOOM_IMAGE_MODULE_BUILD_PATH="$<TARGET_FILE:loom_image_oiio>")
install(TARGETS loom_image_oiio LIBRARY DESTINATION lib/loom)
