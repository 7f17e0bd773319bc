cmake_minimum_required(VERSION 3.25)
project(Loom VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(LoomTarget)

# The runtime alone (core, effects, scene, renderer, the shader graph and its importer): no
# editor, no Embree reference, no `loom` command, no tests; it needs neither ImGui nor Embree.
option(LOOM_RUNTIME_ONLY "build only what a game links" OFF)

# Each folder finds the packages it uses (docs/architecture.md); what they find is seen by all.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(shadergraph)
add_subdirectory(engine)
add_subdirectory(plugin)
if(NOT LOOM_RUNTIME_ONLY)
    add_subdirectory(tools)
endif()
include(cmake/LoomPackage.cmake)

include(CTest)
if(BUILD_TESTING AND NOT LOOM_RUNTIME_ONLY)
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests)
endif()
