#pragma once
// The seam between the engine and its image module: OpenImageIO, and the web of libraries it
// links (OpenCV, GDAL, FFmpeg, ...: about 0.4 s to load), lives in a shared module that the
// engine loads the first time it reads an image other than a plain PNG (image.cpp; PNGs are
// read and written with libpng: png_reader.h), so that commands that touch no such image never
// load it. Where the module is looked for: docs/textures.md.
//
// A plain C table of functions, so that the module and the engine share no C++ types; the
// version changes whenever the table does, and the engine refuses a module of another version.
#include <cstddef>
#include <cstdint>

extern "C" {

#define LOOM_IMAGE_MODULE_VERSION 2  // 2: no writePng (the engine writes PNGs with libpng)
#define LOOM_IMAGE_MODULE_ENTRY "loom_image_module"

// What an opened image's header says, before any pixel is read.
struct LoomImageHeader {
    int width, height, depth, channels;
};

struct LoomImageModule {
    int version;  // LOOM_IMAGE_MODULE_VERSION
    // Opens `size` bytes as an image of the format `hint` names by its extension ("memory.png"),
    // reading only these bytes (no file is opened), with straight (unassociated) alpha. Returns
    // a handle and fills `header`, or returns null and writes why into `error`.
    void* (*open)(const uint8_t* bytes, size_t size, const char* hint, LoomImageHeader* header,
                  char* error, size_t errorSize);
    // Reads the first subimage as 8 bits per channel, header->channels per pixel, rows top to
    // bottom, into `pixels` (width * height * channels bytes). Returns 0 and writes `error` on
    // failure.
    int (*read)(void* handle, uint8_t* pixels, char* error, size_t errorSize);
    void (*close)(void* handle);
};

// The module's one exported symbol, LOOM_IMAGE_MODULE_ENTRY.
typedef const LoomImageModule* (*LoomImageModuleEntry)(void);
}
