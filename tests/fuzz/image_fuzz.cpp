// libFuzzer target for images: any bytes through decodeImage, as a glTF's embedded image or a
// texture file is decoded (plain PNGs by the engine's libpng reader, png_reader.cpp; the rest
// by the image module). Decoding must not crash, leak, hang or throw; a decoded image must
// hold width x height RGBA pixels within the limits.
// Run: tools/fuzz.sh image SECONDS (docs/fuzzing.md).
#include <cstdint>
#include <cstdlib>

#include <engine/image.h>
#include <engine/limits.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<loom::Diagnostic> problems;
    auto image = loom::decodeImage(data, size, "fuzz.png", problems);
    for (const loom::Diagnostic& d : problems) (void)d.format();
    if (image) {
        size_t pixels = size_t(image->width) * size_t(image->height);
        if (image->width <= 0 || image->height <= 0 || pixels > loom::limits::kImagePixels ||
            image->rgba.size() != pixels * 4)
            std::abort();
    } else if (problems.empty()) {
        std::abort();  // a refusal always says why
    }
    return 0;
}
