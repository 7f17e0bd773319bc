# libFuzzer target for the graph loaders (docs/shadergraph.md, "Fuzzing the loaders"). Needs
# clang and the whole build configured with -fsanitize=fuzzer-no-link,address,undefined.
add_executable(sg_load_fuzz sg_load_fuzz.cpp)
target_link_libraries(sg_load_fuzz PRIVATE shadergraph)
target_link_options(sg_load_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_options(sg_load_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
loom_warnings(sg_load_fuzz)
