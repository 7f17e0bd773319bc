# The installed package (docs/game.md): `cmake --install build --prefix P` puts the libraries
# in P/lib, their headers in P/include/loom, the engine's shaders and GLSL includes in
# P/share/loom, the image module in P/lib/loom and this package's config in P/lib/cmake/Loom,
# so that a game's CMakeLists says find_package(Loom REQUIRED) and links Loom::runtime and
# Loom::graph (or Loom::editor, Loom::reference, Loom::graph_editor).
include(CMakePackageConfigHelpers)
if(LOOM_RUNTIME_ONLY)
    set(LOOM_PACKAGE_COMPONENTS runtime graph)
else()
    set(LOOM_PACKAGE_COMPONENTS runtime graph reference editor graph_editor)
endif()
install(EXPORT LoomTargets NAMESPACE Loom:: DESTINATION lib/cmake/Loom)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/LoomConfig.cmake.in
    ${PROJECT_BINARY_DIR}/LoomConfig.cmake INSTALL_DESTINATION lib/cmake/Loom)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LoomConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/LoomConfig.cmake ${PROJECT_BINARY_DIR}/LoomConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/loom_prefix.cpp
        DESTINATION lib/cmake/Loom)
