add_executable(loom
    loom.cpp
    loom_render.cpp
    loom_variants.cpp
    loom_check.cpp
    loom_bench.cpp
    loom_play.cpp
    loom_shadowcheck.cpp
    loom_textures.cpp
    loom_edit.cpp
    loom_compile.cpp
    loom_preview.cpp
    loom_bench_edit.cpp
    loom_bench_browser.cpp
    loom_bench_open.cpp
    loom_bench_truth.cpp
    open_scene.cpp
)
find_package(CLI11 REQUIRED)
target_link_libraries(loom PRIVATE Loom::editor Loom::reference Loom::graph_editor CLI11::CLI11)
target_compile_definitions(loom PRIVATE LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
loom_warnings(loom)
# Installed beside the image module's lib/loom (the engine looks in ../lib/loom from the
# program's folder: docs/textures.md).
install(TARGETS loom RUNTIME DESTINATION bin)
