# The engine, one target per subsystem (docs/architecture.md). The arrows point one way:
#   core <- effects <- scene <- renderer <- editor;  scene <- reference <- editor
# Each subsystem finds the packages it uses itself: a build of the runtime alone
# (-DLOOM_RUNTIME_ONLY=ON) needs neither ImGui nor Embree.
add_subdirectory(core)
add_subdirectory(effects)
add_subdirectory(scene)
add_subdirectory(renderer)
if(NOT LOOM_RUNTIME_ONLY)
    add_subdirectory(reference)
    add_subdirectory(editor)
endif()

# The engine's own files, used from the source tree by the build tree's programs and installed
# to share/loom (engine/engine_files.h).
install(DIRECTORY shaders glsl DESTINATION share/loom)

# A game is every runtime part: the renderer and what it stands on. Loom::runtime.
add_library(loom_runtime INTERFACE)
add_library(Loom::runtime ALIAS loom_runtime)
set_target_properties(loom_runtime PROPERTIES EXPORT_NAME runtime)
target_link_libraries(loom_runtime INTERFACE loom_renderer)
install(TARGETS loom_runtime EXPORT LoomTargets)
