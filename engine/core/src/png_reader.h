#pragma once
// PNG files, read (and written) with libpng in the engine itself: the content's textures are
// PNGs, and reading them this way does not load the image module (OpenImageIO and its web of
// libraries, 0.4 s and more: image_module.h). Other images are read through the module.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace loom {

struct PngPixels {
    int width = 0, height = 0, channels = 0;  // channels: 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA
    std::vector<uint8_t> pixels;              // rows top to bottom
};

// Whether `bytes` are a PNG whose header says 16 bits per channel or fewer (every valid one,
// palette images included): what readPng reads.
bool isPlainPng(const uint8_t* bytes, size_t size);

// The header's size, before any pixel is read (to check it against the limits). False with
// `error` set when libpng refuses the header.
bool readPngHeader(const uint8_t* bytes, size_t size, int& width, int& height, std::string& error);

// Decodes a PNG: palettes and transparency chunks become RGB(A), gray below 8 bits becomes
// 8-bit gray, 16-bit values the nearest 8-bit ones; no gamma is applied (as the image module
// reads PNGs). False with `error` set when the file is broken.
bool readPng(const uint8_t* bytes, size_t size, PngPixels& out, std::string& error);

// Writes 8-bit RGBA (straight alpha, rows top to bottom) as a PNG file. False on failure.
bool writeRgbaPng(const std::string& path, int width, int height, const uint8_t* rgba);

}  // namespace loom
