#include "png_reader.h"

#include <png.h>

#include <csetjmp>
#include <cstring>

namespace loom {

namespace {

// libpng reads from memory through this, and reports errors by longjmp: the functions that
// call it keep only trivially destructible locals between setjmp and the end.
struct Source {
    const uint8_t* bytes;
    size_t size, at;
    char error[256];
};

void readBytes(png_structp png, png_bytep into, png_size_t count) {
    auto* source = static_cast<Source*>(png_get_io_ptr(png));
    if (count > source->size - source->at) png_error(png, "the file ends early");
    std::memcpy(into, source->bytes + source->at, count);
    source->at += count;
}

void onError(png_structp png, png_const_charp message) {
    auto* source = static_cast<Source*>(png_get_error_ptr(png));
    std::snprintf(source->error, sizeof source->error, "%s", message);
    png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

// Reads the header into `info` and sets the transforms to 8-bit gray / gray + alpha / RGB /
// RGBA; with `rows`, reads the pixels into them too.
bool decode(Source& source, int& width, int& height, int& channels, png_bytep* (*rows)(void*),
            void* rowsContext) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &source, onError, onWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        return false;
    }
    png_set_read_fn(png, &source, readBytes);
    png_set_user_limits(png, 0x7fffffff, 0x7fffffff);  // the engine's limits are checked after
    png_read_info(png, info);
    width = int(png_get_image_width(png, info));
    height = int(png_get_image_height(png, info));
    int type = png_get_color_type(png, info);
    if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    // 16 bits: each value to the nearest 8-bit one, round(v / 257), as OpenImageIO gives it.
    if (png_get_bit_depth(png, info) == 16) png_set_scale_16(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    channels = int(png_get_channels(png, info));
    if (rows) {
        png_bytep* pointers = rows(rowsContext);
        if (!pointers) png_error(png, "out of memory");
        png_read_image(png, pointers);
        png_read_end(png, nullptr);
    }
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

struct Rows {
    PngPixels* out;
    std::vector<png_bytep> pointers;
};

}  // namespace

bool isPlainPng(const uint8_t* bytes, size_t size) {
    // Signature, IHDR's length and type, then width, height, bit depth (byte 24).
    return size > 25 && png_sig_cmp(bytes, 0, 8) == 0 && std::memcmp(bytes + 12, "IHDR", 4) == 0 &&
           bytes[24] <= 16;
}

bool readPngHeader(const uint8_t* bytes, size_t size, int& width, int& height, std::string& error) {
    Source source{bytes, size, 0, ""};
    int channels = 0;
    bool ok = decode(source, width, height, channels, nullptr, nullptr);
    if (!ok) error = source.error[0] ? source.error : "libpng refused the file";
    return ok;
}

bool readPng(const uint8_t* bytes, size_t size, PngPixels& out, std::string& error) {
    Source source{bytes, size, 0, ""};
    Rows rows{&out, {}};
    // The pixel buffer is made once the header is known, outside libpng's jumps.
    auto makeRows = [](void* context) -> png_bytep* {
        auto* r = static_cast<Rows*>(context);
        PngPixels& p = *r->out;
        p.pixels.assign(size_t(p.width) * p.height * p.channels, 0);
        r->pointers.resize(size_t(p.height));
        for (int y = 0; y < p.height; ++y)
            r->pointers[size_t(y)] = p.pixels.data() + size_t(y) * p.width * p.channels;
        return r->pointers.data();
    };
    bool ok = decode(source, out.width, out.height, out.channels, makeRows, &rows);
    if (!ok) error = source.error[0] ? source.error : "libpng refused the file";
    return ok;
}

bool writeRgbaPng(const std::string& path, int width, int height, const uint8_t* rgba) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGBA;  // 8-bit sRGB values with straight alpha, written as they are
    bool ok = png_image_write_to_file(&image, path.c_str(), 0, rgba, 0, nullptr) != 0;
    png_image_free(&image);
    return ok;
}

}  // namespace loom
