# Each TEST() is its own ctest (gtest_discover_tests). Corpus files live in tests/corpus.
loom_test(effect_parser_test SOURCES engine/effect_parser_test.cpp DEPS engine)
loom_test(scene_test SOURCES engine/scene_test.cpp DEPS engine)
loom_test(material_test SOURCES engine/material_test.cpp DEPS engine)
loom_test(keywords_test SOURCES engine/keywords_test.cpp DEPS engine)
loom_test(variants_test SOURCES engine/variants_test.cpp DEPS engine)
loom_test(render_test SOURCES engine/render_test.cpp DEPS engine)
