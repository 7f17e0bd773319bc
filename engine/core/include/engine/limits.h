#pragma once
// The limits content files are held to (docs/project.md, "Limits"). Each has its own
// diagnostic code; content past one is refused with that code instead of loaded, so a
// stranger's file cannot make Loom allocate gigabytes, recurse without end or hang.
#include <cstddef>

namespace loom::limits {

// limit.file_size: a text file read whole (.shader and its #includes, .mat, node .json).
inline constexpr size_t kTextFileBytes = size_t(16) << 20;
// limit.file_size: a .gltf / .glb file and each external buffer or image it names.
inline constexpr size_t kSceneFileBytes = size_t(1) << 30;
// limit.depth: arrays and objects nested in one JSON document (.mat, .gltf, node .json).
inline constexpr int kJsonDepth = 64;
// limit.image_size: checked from the image's header, before any pixel is decoded.
inline constexpr int kImageSide = 16384;
inline constexpr size_t kImagePixels = size_t(64) << 20;  // 256 MiB as RGBA8
// limit.decoded_size: the data one scene's compressed meshes decode to (Draco,
// EXT_meshopt_compression), summed from what the file claims before anything is decoded: a
// compressed file unpacks to no more than the largest plain one Loom reads.
inline constexpr size_t kDecodedBytes = kSceneFileBytes;
// limit.triangles: triangles in one scene, summed over its meshes.
inline constexpr size_t kSceneTriangles = size_t(16) << 20;
// limit.shadow_lights: shadow-map memory of one scene (16-bit depth; a 2048 cube map is
// 48 MiB). Lights past it draw without shadows, with a warning naming them.
inline constexpr size_t kShadowMapBytes = size_t(512) << 20;

}  // namespace loom::limits
