#pragma once
// CPU-side images and textures: plain PNGs (8 bits per channel or fewer) decoded and PNGs
// written with libpng, every other image with OpenImageIO in the image module the engine loads
// the first time it meets one (docs/textures.md). GPU upload is the renderer's job.
//
//     std::vector<loom::Diagnostic> problems;
//     auto tex = loom::loadTexture("content/textures/brick-color.png",
//                                  loom::ColorSpace::Srgb, problems);
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"

namespace loom {

// 8-bit RGBA, rows top to bottom as in the file.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4
};

enum class ColorSpace { Srgb, Linear };  // base color is sRGB; normal, gloss, height linear
enum class TextureKind { Texture2D, Cube };

// A texture asset. `faces` has one image for Texture2D and six (+X, -X, +Y, -Y, +Z, -Z) for
// Cube. `revision` grows when hot reload replaces the pixels, so GPU copies know to refresh.
struct Texture {
    std::string path;  // file it came from, or "<gltf>#image3", or a built-in name
    TextureKind kind = TextureKind::Texture2D;
    ColorSpace colorSpace = ColorSpace::Srgb;
    std::vector<Image> faces;
    uint64_t revision = 0;
};

std::optional<Image> loadImage(const std::string& path, std::vector<Diagnostic>& problems);
// `name` is used in messages only (for glTF-embedded images, e.g. "scene.glb#image2").
std::optional<Image> decodeImage(const uint8_t* bytes, size_t size, const std::string& name,
                                 std::vector<Diagnostic>& problems);
bool writePng(const std::string& path, const Image& image);

std::shared_ptr<Texture> loadTexture(const std::string& path, ColorSpace colorSpace,
                                     std::vector<Diagnostic>& problems);
// A cube map from one file: a horizontal/vertical cross (4:3 or 3:4) or an equirectangular
// (2:1) image; or from six files given in +X -X +Y -Y +Z -Z order.
std::shared_ptr<Texture> loadCubeTexture(const std::vector<std::string>& paths,
                                         std::vector<Diagnostic>& problems);

// The direction through point (s, t) of cube face `face` (+X -X +Y -Y +Z -Z), s and t in
// -1..1 with t = -1 at the face's top row: OpenGL's cube-map face orientation, which
// loadCubeTexture's faces follow.
std::array<float, 3> cubeFaceDirection(int face, float s, float t);

// 1x1 (or 1x1x6) built-ins: "white", "black", "gray", "bump" (flat tangent normal).
// Returns nullptr for other names.
std::shared_ptr<Texture> builtinTexture(const std::string& name, TextureKind kind);

}  // namespace loom
