# Shader graph tests: no GL, no engine. Each TEST is its own ctest.
loom_test(sg_rules_test SOURCES sg_rules_test.cpp DEPS shadergraph)
loom_test(sg_operations_test SOURCES sg_operations_test.cpp DEPS shadergraph)
loom_test(sg_groups_test SOURCES sg_groups_test.cpp DEPS shadergraph)
loom_test(sg_random_edit_test SOURCES sg_random_edit_test.cpp DEPS shadergraph)
loom_test(sg_library_test SOURCES sg_library_test.cpp DEPS shadergraph)
loom_test(sg_material_file_test SOURCES sg_material_file_test.cpp DEPS shadergraph)
loom_test(sg_compile_graph_test SOURCES sg_compile_graph_test.cpp DEPS shadergraph)
loom_test(sg_compiler_test SOURCES sg_compiler_test.cpp DEPS shadergraph)
