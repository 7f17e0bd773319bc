# scene: meshes, the scene graph, picking, glTF reading, validating and writing, scene edits
# with their undo history, `loom check`. No GL. Reading and validating glTF: src/gltf/ (the
# loader, the validator and the accessor decoder they share); writing it: src/gltf_*writer.cpp.
# Compressed glTF: libdraco (KHR_draco_mesh_compression; Debian's tinygltf is built without
# it) and meshoptimizer (EXT_meshopt_compression), both only in src/gltf/.
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
loom_library(loom_scene EXPORT_NAME scene
    SOURCES
        src/mesh.cpp
        src/pick.cpp
        src/scene_edit.cpp
        src/gltf/gltf_accessor.cpp
        src/gltf/gltf_compression.cpp
        src/gltf/gltf_meshopt.cpp
        src/gltf/gltf_draco.cpp
        src/gltf/gltf_loader.cpp
        src/gltf/gltf_loader_scene.cpp
        src/gltf/gltf_loader_mesh.cpp
        src/gltf/gltf_validate.cpp
        src/gltf/gltf_validate_schema.cpp
        src/gltf/gltf_validate_walk.cpp
        src/gltf/gltf_validate_loader.cpp
        src/gltf/gltf_validate_rules.cpp
        src/gltf/gltf_validate_data.cpp
        src/gltf_writer.cpp
        src/gltf_value_writer.cpp
        src/gltf_mesh_writer.cpp
        src/gltf_standin_writer.cpp
        src/gltf_json_writer.cpp
        src/check.cpp
    PUBLIC_DEPS
        loom_effects
    PRIVATE_DEPS
        TinyGLTF::TinyGLTF
        meshoptimizer::meshoptimizer
        draco::draco
)
