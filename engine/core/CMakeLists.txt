# core: diagnostics, the project boundary, content files, images, start-up marks, the work
# queue. No GL, no glslang, no glTF.
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)  # the engine reads plain PNGs itself (src/png_reader.h)
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
loom_library(loom_core EXPORT_NAME core
    SOURCES
        src/diagnostics.cpp
        src/startup.cpp
        src/project.cpp
        src/content_file.cpp
        src/engine_files.cpp
        src/image.cpp
        src/png_reader.cpp
    PUBLIC_DEPS
        glm::glm
        nlohmann_json::nlohmann_json
        Threads::Threads
    PRIVATE_DEPS
        PNG::PNG
        ${CMAKE_DL_LIBS}
)
# Where the build tree finds the engine's shaders and GLSL includes (engine/engine_files.h).
target_compile_definitions(loom_core PRIVATE LOOM_SOURCE_ENGINE_DIR="${PROJECT_SOURCE_DIR}/engine")

# The image module: OpenImageIO and the libraries it links, loaded the first time an image is
# read that is not a plain PNG (src/image_module.h), so that a command that touches no such
# image never loads them. It is written beside the programs (build/bin) and installed to
# lib/loom; where the engine looks for it: docs/textures.md.
# Debian 12's OpenImageIO CMake config references files of packages we may not have;
# its pkg-config file works (docs/architecture.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
add_library(loom_image_oiio MODULE image_oiio/image_oiio.cpp)
target_include_directories(loom_image_oiio PRIVATE src)
target_link_libraries(loom_image_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(loom_image_oiio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden)
loom_warnings(loom_image_oiio)
add_dependencies(loom_core loom_image_oiio)
target_compile_definitions(loom_core PRIVATE
    LOOM_IMAGE_MODULE_FILE="$<TARGET_FILE_NAME:loom_image_oiio>"
    LOOM_IMAGE_MODULE_BUILD_PATH="$<TARGET_FILE:loom_image_oiio>")
install(TARGETS loom_image_oiio LIBRARY DESTINATION lib/loom)
