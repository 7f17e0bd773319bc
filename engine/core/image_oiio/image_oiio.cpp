// The image module (engine/core/src/image_module.h): decoding from memory with OpenImageIO, in a
// shared module of its own so that the engine loads OpenImageIO only when it first reads an
// image that is not a plain PNG (those it reads with libpng, png_reader.cpp).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <memory>
#include <string>

#include "image_module.h"

namespace {

void tell(const std::string& why, char* error, size_t errorSize) {
    if (errorSize == 0) return;
    size_t n = std::min(why.size(), errorSize - 1);
    std::memcpy(error, why.data(), n);
    error[n] = '\0';
}

// An opened image keeps the bytes' reader alive as long as the decoder that reads them.
struct Opened {
    OIIO::Filesystem::IOMemReader memory;
    std::unique_ptr<OIIO::ImageInput> input;
    Opened(const uint8_t* bytes, size_t size) : memory(bytes, size) {}
};

void* openImage(const uint8_t* bytes, size_t size, const char* hint, LoomImageHeader* header,
                char* error, size_t errorSize) {
    auto opened = std::make_unique<Opened>(bytes, size);
    // OpenImageIO 2.4's ImageInput::open(name, config, proxy) ignores the proxy when given a
    // config, so the reader is created, pointed at the memory and opened in three steps.
    opened->input = OIIO::ImageInput::create(hint, false, nullptr, &opened->memory);
    // Textures keep alpha as the file stores it (PNG: straight): no premultiplying on reading.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageSpec spec;
    if (!opened->input || !opened->input->set_ioproxy(&opened->memory) ||
        !opened->input->open(hint, spec, config)) {
        tell(opened->input ? opened->input->geterror() : OIIO::geterror(), error, errorSize);
        return nullptr;
    }
    const OIIO::ImageSpec& read = opened->input->spec();
    *header = {read.width, read.height, read.depth, read.nchannels};
    return opened.release();
}

int readImage(void* handle, uint8_t* pixels, char* error, size_t errorSize) {
    auto* opened = static_cast<Opened*>(handle);
    int channels = opened->input->spec().nchannels;
    if (opened->input->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, pixels)) return 1;
    tell(opened->input->geterror(), error, errorSize);
    return 0;
}

void closeImage(void* handle) {
    delete static_cast<Opened*>(handle);
}

const LoomImageModule kModule{LOOM_IMAGE_MODULE_VERSION, openImage, readImage, closeImage};

}  // namespace

extern "C" __attribute__((visibility("default"))) const LoomImageModule* loom_image_module() {
    return &kModule;
}
