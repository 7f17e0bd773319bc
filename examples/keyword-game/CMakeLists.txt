# keyword-game: a game on Loom, built against the installed package (docs/game.md).
#
#     cmake --install build --prefix /opt/loom                 # in Loom's checkout
#     cmake -S examples/keyword-game -B game -DCMAKE_PREFIX_PATH=/opt/loom
#     cmake --build game && game/keyword-game content/scenes/shadows.gltf
cmake_minimum_required(VERSION 3.25)
project(keyword-game LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Loom REQUIRED)

add_executable(keyword-game main.cpp)
# The runtime draws scenes; graph draws the shader graph's .mat files.
target_link_libraries(keyword-game PRIVATE Loom::runtime Loom::graph)
target_compile_options(keyword-game PRIVATE -Wall -Wextra -Wpedantic)
