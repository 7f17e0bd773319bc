# libFuzzer targets, one per loader (docs/fuzzing.md); tools/fuzz.sh builds and runs them.
# Built only with -DLOOM_FUZZ=ON and clang, the whole build configured with
# -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr so the libraries are
# instrumented too (vptr: Debian's glslang has no RTTI).
set(LOOM_FUZZ_SANITIZE -fsanitize=fuzzer,address,undefined -fno-sanitize=vptr)
function(loom_fuzz_target name)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
    target_compile_options(${name}_fuzz PRIVATE ${LOOM_FUZZ_SANITIZE})
    target_link_options(${name}_fuzz PRIVATE ${LOOM_FUZZ_SANITIZE})
    target_compile_definitions(${name}_fuzz PRIVATE
        LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        LOOM_FUZZ_SCRATCH="${PROJECT_BINARY_DIR}/fuzz-scratch")
    loom_warnings(${name}_fuzz)
endfunction()

loom_fuzz_target(gltf Loom::scene Loom::graph)
loom_fuzz_target(material Loom::graph)
loom_fuzz_target(effect Loom::effects)
loom_fuzz_target(nodes shadergraph)
loom_fuzz_target(graph shadergraph)
loom_fuzz_target(image Loom::core)
