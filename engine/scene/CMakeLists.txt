# scene: meshes, the scene graph, picking, glTF reading, validating and writing, scene edits
# with their undo history, `loom check`. No GL. Reading and validating glTF: src/gltf/ (the
# loader, the validator and the accessor decoder they share); writing it: src/gltf_*writer.cpp.
find_package(TinyGLTF REQUIRED)
loom_library(loom_scene EXPORT_NAME scene
    SOURCES
        src/mesh.cpp
        src/pick.cpp
        src/scene_edit.cpp
        src/gltf/gltf_accessor.cpp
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
        src/gltf_json_writer.cpp
        src/check.cpp
    PUBLIC_DEPS
        loom_effects
    PRIVATE_DEPS
        TinyGLTF::TinyGLTF
)
