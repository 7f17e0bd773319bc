# Each TEST() is its own ctest (gtest_discover_tests). Corpus files live in tests/corpus.
loom_test(effect_parser_test SOURCES engine/effect_parser_test.cpp DEPS Loom::effects)
loom_test(scene_test SOURCES engine/scene_test.cpp DEPS Loom::renderer)
loom_test(scene_edit_test SOURCES engine/scene_edit_test.cpp DEPS Loom::renderer)
loom_test(gltf_validate_test SOURCES engine/gltf_validate_test.cpp DEPS Loom::scene Loom::graph)
# It runs `loom render` and the glTF tools (gltfpack, draco_transcoder, gltf-pipeline) on the
# content scenes.
loom_test(gltf_pipeline_test SOURCES engine/gltf_pipeline_test.cpp DEPS Loom::renderer Loom::graph)
target_compile_definitions(gltf_pipeline_test PRIVATE LOOM_COMMAND="$<TARGET_FILE:loom>")
add_dependencies(gltf_pipeline_test loom)
# It checks the serializer's number layout (engine/scene/src/gltf_json.h) and saves graph materials.
loom_test(scene_save_test SOURCES engine/scene_save_test.cpp DEPS Loom::renderer Loom::graph)
target_include_directories(scene_save_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/scene/src)
# It writes test images with OpenImageIO directly.
loom_test(material_test SOURCES engine/material_test.cpp DEPS Loom::renderer PkgConfig::OIIO)
loom_test(project_test SOURCES engine/project_test.cpp DEPS Loom::core)
loom_test(image_module_test SOURCES engine/image_module_test.cpp DEPS Loom::renderer)
loom_test(png_reader_test SOURCES engine/png_reader_test.cpp DEPS Loom::renderer)
loom_test(keywords_test SOURCES engine/keywords_test.cpp DEPS Loom::effects)
loom_test(variants_test SOURCES engine/variants_test.cpp DEPS Loom::effects)
loom_test(render_test SOURCES engine/render_test.cpp DEPS Loom::renderer)
loom_test(check_test SOURCES engine/check_test.cpp DEPS Loom::scene Loom::graph)
loom_test(golden_test SOURCES engine/golden_test.cpp DEPS Loom::renderer Loom::graph)
loom_test(behaviour_test SOURCES engine/behaviour_test.cpp DEPS Loom::renderer)
loom_test(shadow_reference_test SOURCES engine/shadow_reference_test.cpp DEPS Loom::renderer Loom::reference)
loom_test(shadow_test SOURCES engine/shadow_test.cpp DEPS Loom::renderer Loom::reference)
loom_test(truth_view_test SOURCES engine/truth_view_test.cpp DEPS Loom::editor)
loom_test(editor_test SOURCES engine/editor_test.cpp DEPS Loom::editor Loom::graph glfw)
loom_test(editor_scene_test SOURCES engine/editor_scene_test.cpp DEPS Loom::editor Loom::graph glfw)

# The `loom` command as a user runs it: exit status and what it prints.
function(loom_cli_test name status regex)
    add_test(NAME cli.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh ${status} ${regex} --
                     $<TARGET_FILE:loom> ${ARGN}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
set(CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
loom_cli_test(help 0 "variants +List every pass x keyword combination" --help)
loom_cli_test(bad_usage_exits_2 2 "required|Run with --help" render)
loom_cli_test(check_broken_effect_exits_1 1
    "unclosed_shader\\.shader:[0-9]+:[0-9]+: error: .*\\[effect\\.unclosed_block\\]"
    check ${CORPUS}/effects/unclosed_shader.shader)
loom_cli_test(check_glsl_error_names_line 1
    "undeclared\\.shader:11:44: error: 'missingValue'.*\\[glsl\\.error\\]"
    check ${CORPUS}/glsl/undeclared.shader)
loom_cli_test(check_several_files_counts_errors 1 "3 files checked: [1-9][0-9]* errors"
    check content/shaders/glossy.shader ${CORPUS}/effects/unknown_state.shader
          ${CORPUS}/glsl/type_mismatch.shader)
loom_cli_test(check_content_is_clean 0 "0 errors"
    check content/shaders/glossy.shader content/shaders/table91.shader content/scenes/lights.gltf)
loom_cli_test(variants_table91_json 0
    "\"unique_fragment\":12,\"unique_vertex\":1,\"variants\":768"
    variants content/shaders/table91.shader --json)
loom_cli_test(variants_compare 0 "Light +[0-9]+/[0-9]+ +[0-9]+/[0-9]+ +1\\.00 +1\\.00"
    variants content/shaders/glossy.shader --compare content/shaders/glossy.shader)
loom_cli_test(bench_variants_json 0 "\"stage_compiles\":13,.*\"variants\":768"
    bench variants --json --repeat 1)
# Two editor processes (one fills the Mesa cache): the final frame is reached and reported.
loom_cli_test(bench_open_json 0 "\"cold\":false,\"final_ms\":[1-9][0-9.]*,\"first_frame_ms\":[1-9]"
    bench open --warm --runs 1 --width 640 --height 360 --json)
# Six instances of one graph material, each its own color: the final frame is reached.
loom_cli_test(bench_open_generate_instances_json 0 "\"final_ms\":[1-9][0-9.]*,.*\"instances\":6,\"materials\":0,"
    bench open --generate-instances 6 --warm --runs 1 --width 640 --height 360 --json)
loom_cli_test(render_lights 0 "wrote .*lights-cli\\.png \\(160x90, [0-9]+ draws: 3 base, 9 light, [0-9]+ into 3 shadow maps"
    render content/scenes/lights.gltf -o ${CMAKE_CURRENT_BINARY_DIR}/lights-cli.png
           --width 160 --height 90)
loom_cli_test(render_missing_camera_exits_1 1 "no camera named 'Nope'"
    render content/scenes/lights.gltf -o ${CMAKE_CURRENT_BINARY_DIR}/x.png --camera Nope)
loom_cli_test(render_bad_keyword_exits_2 2 "NAME=on or NAME=off"
    render content/scenes/lights.gltf -o ${CMAKE_CURRENT_BINARY_DIR}/x.png --keyword SHADOW)
loom_cli_test(shadowcheck_json 0
    "\"covered_px\":[0-9]+.*\"iou\":0\\.99.*\"outside_band_px\":0.*\"reference_ms\""
    shadowcheck content/scenes/shadow-wall-spot.gltf --json --width 256 --height 256)
loom_cli_test(shadowcheck_zero_bias_exits_1 1 "Sun +directional .*FAILED"
    shadowcheck content/scenes/shadow-resting-directional.gltf --width 256 --height 256
                --normal-offset 0 --depth-bias 0 --slope-factor 0 --slope-units 0)
loom_cli_test(shadowcheck_unknown_light_exits_1 1 "no shadow-casting light named 'Moon'"
    shadowcheck content/scenes/shadows.gltf --light Moon)
# The truth view (docs/shadows.md): `loom render --truth-view` counts as `loom shadowcheck` does.
add_test(NAME cli.render_truth_view_counts_as_shadowcheck
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/truth_view_counts.sh $<TARGET_FILE:loom>
                 ${CMAKE_CURRENT_BINARY_DIR}/truth-view
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.render_truth_view_counts_as_shadowcheck PROPERTIES TIMEOUT 300)
loom_cli_test(render_truth_view_json 0
    "\"lights\":\\[\\{\"band_px\":1,\"covered_px\":[1-9][0-9]*,\"false_lit_px\":[0-9]+,\"false_shadow_px\":[0-9]+,.*\"light\":\"Sun\""
    render content/scenes/shadow-resting-directional.gltf --truth-view --json --width 160 --height 90
           -o ${CMAKE_CURRENT_BINARY_DIR}/truth-cli.png)
loom_cli_test(render_truth_view_prints_the_counts 0
    "truth view: Point +point +[0-9]+ false shadow px, [0-9]+ false lit px \\([0-9]+ outside the 1-px band\\) of [1-9][0-9]* px"
    render content/scenes/shadow-sphere-point.gltf --truth-view --width 160 --height 90
           -o ${CMAKE_CURRENT_BINARY_DIR}/truth-cli-point.png)
loom_cli_test(render_truth_view_unknown_light_exits_1 1
    "shadow-wall-spot\\.gltf: no shadow-casting light named 'Moon' for --truth-view"
    render content/scenes/shadow-wall-spot.gltf --truth-view --light Moon
           -o ${CMAKE_CURRENT_BINARY_DIR}/x.png)
loom_cli_test(render_light_needs_the_truth_view_exits_2 2 "--light requires --truth-view"
    render content/scenes/shadow-wall-spot.gltf --light Spot -o ${CMAKE_CURRENT_BINARY_DIR}/x.png)
loom_cli_test(bench_truth_json 0
    "\"runs\":\\[\\{\"compare_ms_p50\":[0-9.]+,\"covered_px\":[1-9][0-9]*,.*\"moved\":\"Sun\",\"p50_ms\":[0-9.]+,\"p95_ms\":[0-9.]+,.*\"samples\":2\\}"
    bench truth content/scenes/shadow-resting-directional.gltf --samples 2 --width 160 --height 90 --json)
loom_cli_test(compile_graph_prints_effect 0 "Shader \"Graph/custom_ok\" \\{"
    compile ${CORPUS}/compile/custom_ok.mat)
loom_cli_test(compile_broken_graph_exits_1 1 "error: node [0-9]+.*\\[graph\\.cycle\\]"
    compile ${CORPUS}/graphs/cycle.mat)
# `loom preview`: a node's preview headless (what the image holds: graph_preview_test); bad
# input names what and where, and exits 1.
loom_cli_test(preview_writes_the_node_it_names 0
    "wrote .*preview-glossy\\.png \\(64x64: node 4 'Glossy', on a cube\\)"
    preview content/materials/silver.mat --node Glossy --mesh cube --size 64
    -o ${CMAKE_CURRENT_BINARY_DIR}/preview-glossy.png)
loom_cli_test(preview_unknown_node_exits_1 1
    "silver\\.mat: error: no node named 'Nope'. its nodes are: 1 'Height' .* 4 'Glossy'"
    preview content/materials/silver.mat --node Nope -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(preview_unknown_mesh_exits_1 1 "--mesh wants sphere, cube or plane, got 'cone'"
    preview content/materials/silver.mat --node Glossy --mesh cone
    -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(preview_unknown_output_exits_1 1
    "silver\\.mat: error: node 4: Glossy has no output 'Shine' to preview \\[slot\\.not_found\\]"
    preview content/materials/silver.mat --node Glossy --slot Shine
    -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(preview_output_node_exits_1 1
    "node 16: Output has no output to preview \\[graph\\.no_output\\]"
    preview content/materials/silver.mat --node 16 -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(preview_broken_graph_exits_1 1 "cycle\\.mat: error: node [0-9]+.*\\[graph\\.cycle\\]"
    preview ${CORPUS}/graphs/cycle.mat --node 1 -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(preview_glsl_error_names_the_node 1
    "node 1 'Custom GLSL': 'brightnes' : undeclared identifier"
    preview ${CORPUS}/compile/custom_typo.mat --node 2 -o ${CMAKE_CURRENT_BINARY_DIR}/nope.png)
loom_cli_test(check_graph_glsl_error_names_node 1
    "custom_typo\\.mat#graph:[0-9]+:[0-9]+: error: node 1 'Custom GLSL': 'brightnes' : undeclared identifier"
    check ${CORPUS}/compile/custom_typo.mat)
# A graph material's problem keeps the graph's own code and node as data (Diagnostic::origin).
loom_cli_test(check_json_names_the_graph_code_and_node 1
    "\"code\":\"material\\.import\",.*\"origin\":\\{\"code\":\"graph\\.cycle\",\"node\":2,\"node_title\":\"Negate\",\"slot\":\"In\"\\}"
    check --json ${CORPUS}/graphs/cycle.mat)
loom_cli_test(check_json_names_the_node_of_a_glsl_error 1
    "\"code\":\"glsl\\.error\",.*\"origin\":\\{\"code\":\"\",\"node\":1,\"node_title\":\"Custom GLSL\",\"slot\":\"\"\\}"
    check --json ${CORPUS}/compile/custom_typo.mat)
loom_cli_test(check_names_the_graph_node_and_its_title 1
    "cycle\\.mat: error: node 2 'Negate' slot 'In': .* \\[graph\\.cycle\\] \\[material\\.import\\]"
    check ${CORPUS}/graphs/cycle.mat)
loom_cli_test(variants_graph_material 0 "custom_ok\\.mat: 7 variants"
    variants ${CORPUS}/compile/custom_ok.mat)
# Material instances (docs/materials.md): named with their parents, never compiled themselves.
loom_cli_test(check_instance_names_its_parents 0
    "custom_ok_instance_of_instance\\.mat: instance of compile/custom_ok_instance\\.mat \\(instance\\) of compile/custom_ok\\.mat \\(graph\\). it compiles nothing of its own"
    check ${CORPUS}/compile/custom_ok_instance_of_instance.mat)
loom_cli_test(check_instance_cycle_exits_1 1
    "parent_cycle_a\\.mat:[0-9]+:[0-9]+: error: .*\\[material\\.parent_cycle\\]"
    check ${CORPUS}/materials/parent_cycle_a.mat)
loom_cli_test(variants_instance_names_its_parent 0
    "custom_ok_instance\\.mat: instance of compile/custom_ok\\.mat \\(graph\\). it compiles nothing of its own: these are its parent's variants"
    variants ${CORPUS}/compile/custom_ok_instance.mat)
loom_cli_test(variants_instance_lists_the_parents_variants 0 "custom_ok_instance\\.mat: 7 variants"
    variants ${CORPUS}/compile/custom_ok_instance.mat)
loom_cli_test(compile_instance_exits_1_naming_the_parent 1
    "custom_ok_instance\\.mat: error: an instance of compile/custom_ok\\.mat \\(graph\\) compiles nothing of its own. compile its parent: loom compile .*/compile/custom_ok\\.mat"
    compile ${CORPUS}/compile/custom_ok_instance.mat)
loom_cli_test(bench_frame_keeps_only_the_named_light 0
    "\"base_passes\":9,.*\"light_passes\":9,.*\"lights\":1,.*\"shadow_maps\":1,"
    bench frame --flat --light Sun --frames 1 --width 64 --height 36 --json)
loom_cli_test(bench_frame_unknown_light_exits_1 1 "has no light node named 'Moon'"
    bench frame --light Moon --frames 1 --width 64 --height 36)
loom_cli_test(bench_edit_json 0 "\"constant\":.*\"glslang_ms_p50\":[0-9.]+.*\"p50_ms\":[0-9.]+"
    bench edit --samples 2 --json)
# Hostile files (tests/corpus/hostile/expected.txt): one ctest each, as `loom check` runs on
# them; a crash, a hang (the timeout), a wrong code or a quoted byte of /etc/passwd fails.
set(HOSTILE ${CORPUS}/hostile)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOSTILE}/expected.txt)
file(STRINGS ${HOSTILE}/expected.txt hostile_lines REGEX "^[^#]")
foreach(line IN LISTS hostile_lines)
    separate_arguments(parts UNIX_COMMAND "${line}")
    list(POP_FRONT parts file)
    add_test(NAME hostile.${file}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile.sh $<TARGET_FILE:loom>
                     ${HOSTILE}/${file} ${parts}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(hostile.${file} PROPERTIES TIMEOUT 30)
endforeach()
# `loom compile` reads a graph file itself: a symlink out of the project is not read either.
add_test(NAME hostile.compile_refuses_a_symlink_out
         COMMAND env LOOM_COMMAND=compile ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile.sh
                 $<TARGET_FILE:loom> ${HOSTILE}/links/passwd.mat path.outside_project)
add_test(NAME hostile.every_file_is_listed
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_listed.sh ${HOSTILE})
# limit.file_size: a 17 MiB material, made sparse at test time rather than committed.
add_test(NAME hostile.file_size_limit
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_big_file.sh $<TARGET_FILE:loom>
                 ${CMAKE_CURRENT_BINARY_DIR}/hostile-big)
loom_cli_test(root_refuses_a_file_outside_it 1
    "lights\\.gltf: error: the file lies outside the project root .*\\[path\\.outside_project\\]"
    --root ${HOSTILE} check content/scenes/lights.gltf)
loom_cli_test(root_after_the_command 0 "1 file checked: 0 errors"
    check content/scenes/lights.gltf --root content)
loom_cli_test(check_refuses_a_symlink_out_of_the_project 1
    "passwd\\.shader: error: the file lies outside the project root .*\\[path\\.outside_project\\]"
    check ${HOSTILE}/links/passwd.shader)
# The real editor window driven with xdotool: key taps shorter than a frame still count.
add_test(NAME editor.quick_key_taps
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/quick_key_taps.sh $<TARGET_FILE:loom>)
# Alone: another test's new editor window would take the keyboard focus.
set_tests_properties(editor.quick_key_taps PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)
add_subdirectory(shadergraph)
target_include_directories(shadow_test PRIVATE ${PROJECT_SOURCE_DIR}/engine/renderer/src)
loom_test(graph_materials_test SOURCES plugin/graph_materials_test.cpp DEPS Loom::graph_editor)
# It drives the plugin's private build worker (plugin/graph_editor/src/graph_compiler.h).
target_include_directories(graph_materials_test PRIVATE ${PROJECT_SOURCE_DIR}/plugin/graph_editor/src)
loom_test(graph_session_test SOURCES plugin/graph_session_test.cpp DEPS Loom::graph_editor)
# Node previews offscreen, and `loom preview` run as a user runs it (the program it runs).
loom_test(graph_preview_test SOURCES plugin/graph_preview_test.cpp DEPS Loom::graph_editor)
target_compile_definitions(graph_preview_test PRIVATE LOOM_PROGRAM="$<TARGET_FILE:loom>")
add_dependencies(graph_preview_test loom)
loom_test(editor_graph_test SOURCES plugin/editor_graph_test.cpp DEPS Loom::graph_editor glfw)
loom_test(editor_preview_test SOURCES plugin/editor_preview_test.cpp DEPS Loom::graph_editor glfw)
loom_test(editor_kill_test SOURCES plugin/editor_kill_test.cpp DEPS Loom::graph_editor)
loom_test(editor_startup_test SOURCES plugin/editor_startup_test.cpp DEPS Loom::graph_editor)

# The arrows that are never drawn and the size rules (docs/architecture.md), on the tracked files.
foreach(check engine-arrows engine-knows-no-graph graph-knows-no-engine gl-only-in-renderer
              packages-where-used file-sizes folder-sizes citations)
    add_test(NAME architecture.${check}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/architecture.sh ${check}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The runtime alone configures without the editor's and the reference's packages.
add_test(NAME package.runtime_only_needs_no_imgui_nor_embree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/runtime_only_configure.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/runtime-only)
set_tests_properties(package.runtime_only_needs_no_imgui_nor_embree PROPERTIES TIMEOUT 120)

# The example game as its user builds it: Loom installed to a prefix, a copy of
# examples/keyword-game outside this tree built against it (the fixture), then run.
string(MD5 GAME_WORK_HASH "${PROJECT_BINARY_DIR}")
set(GAME_WORK /tmp/loom-keyword-game-${GAME_WORK_HASH})
add_test(NAME example_game.build
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/example_game_build.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${GAME_WORK})
set_tests_properties(example_game.build PROPERTIES FIXTURES_SETUP keyword_game TIMEOUT 600)
loom_test(keyword_game_test SOURCES examples/keyword_game_test.cpp DEPS Loom::core
          FIXTURE keyword_game)
target_compile_definitions(keyword_game_test PRIVATE LOOM_GAME_WORK="${GAME_WORK}")

# The loaders' libFuzzer targets (docs/fuzzing.md, tools/fuzz.sh): -DLOOM_FUZZ=ON, clang only.
option(LOOM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(LOOM_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_subdirectory(fuzz)
elseif(LOOM_FUZZ)
    message(WARNING "LOOM_FUZZ needs clang (CXX=clang++); the fuzz targets are not built")
endif()
