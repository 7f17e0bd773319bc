#include "engine/image.h"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "engine/content_file.h"
#include "engine/engine_files.h"
#include "engine/limits.h"
#include "engine/startup.h"
#include "image_module.h"
#include "png_reader.h"

namespace loom {

namespace {

// [SECTION] The image module, loaded on first use (image_module.h)
struct ModuleLoad {
    const LoomImageModule* module = nullptr;
    std::string error;  // why there is none
};

// Where the module is looked for, in order: the engine's module folders (engine/engine_files.h:
// a registered install prefix, beside the program, ../lib/loom from it), then where this build
// wrote it (a program linked elsewhere, such as a fuzz target).
std::vector<std::filesystem::path> moduleCandidates() {
    std::vector<std::filesystem::path> candidates;
    for (const std::filesystem::path& dir : engineModuleDirs())
        candidates.push_back(dir / LOOM_IMAGE_MODULE_FILE);
    candidates.push_back(LOOM_IMAGE_MODULE_BUILD_PATH);
    return candidates;
}

ModuleLoad loadModule() {
    ModuleLoad load;
    load.error = "the image module " LOOM_IMAGE_MODULE_FILE " was not found (docs/textures.md)";
    for (const std::filesystem::path& candidate : moduleCandidates()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(candidate, ec)) continue;
        void* library = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!library) {
            const char* why = dlerror();
            load.error = "cannot load the image module " + candidate.string() + ": " +
                         (why ? why : "unknown error");
            continue;
        }
        auto entry =
            reinterpret_cast<LoomImageModuleEntry>(dlsym(library, LOOM_IMAGE_MODULE_ENTRY));
        const LoomImageModule* module = entry ? entry() : nullptr;
        if (module && module->version == LOOM_IMAGE_MODULE_VERSION) {
            load.module = module;  // stays loaded for the life of the process
            return load;
        }
        load.error = "the image module " + candidate.string() + " is of another version";
        dlclose(library);
    }
    return load;
}

const ModuleLoad& imageModule() {
    static const ModuleLoad load = loadModule();  // once, thread-safe
    return load;
}

// [SECTION] Decoding
// OpenImageIO's errors can span lines; a diagnostic's message is one.
Diagnostic problem(DiagnosticCode code, const std::string& file, std::string message) {
    while (!message.empty() && message.back() == '\n') message.pop_back();
    for (size_t at = message.find('\n'); at != std::string::npos; at = message.find('\n', at))
        message.replace(at, 1, "; ");
    return makeDiagnostic(code, Severity::Error, file, {}, 0, 0, std::move(message));
}

// Any channel count to RGBA: 1 = gray, 2 = gray + alpha, 3 = RGB, 4+ = RGBA (extra dropped).
Image toRgba(const std::vector<uint8_t>& pixels, int width, int height, int channels) {
    Image image{width, height, std::vector<uint8_t>(size_t(width) * height * 4, 255)};
    for (size_t i = 0; i < size_t(width) * height; ++i) {
        const uint8_t* src = &pixels[i * channels];
        uint8_t* dst = &image.rgba[i * 4];
        if (channels <= 2) {
            dst[0] = dst[1] = dst[2] = src[0];
            if (channels == 2) dst[3] = src[1];
        } else {
            std::memcpy(dst, src, size_t(std::min(channels, 4)));
        }
    }
    return image;
}

// An image opened by the module, closed when it goes.
struct OpenedImage {
    const LoomImageModule* module;
    void* handle;
    LoomImageHeader spec;
    ~OpenedImage() {
        if (handle) module->close(handle);
    }
};

// The header's claim, before a pixel is allocated: a few-KB PNG may say 30000 x 30000.
bool withinLimits(int width, int height, const std::string& name,
                  std::vector<Diagnostic>& problems) {
    if (width > limits::kImageSide || height > limits::kImageSide ||
        size_t(std::max(width, 0)) * size_t(std::max(height, 0)) > limits::kImagePixels) {
        problems.push_back(problem(DiagnosticCode::LimitImageSize, name,
                                   "the image is " + std::to_string(width) + "x" +
                                       std::to_string(height) + "; the limit is " +
                                       std::to_string(limits::kImageSide) + " on a side and " +
                                       std::to_string(limits::kImagePixels >> 20) + " Mpixels"));
        return false;
    }
    return true;
}

// A PNG of at most 8 bits per channel, with libpng (png_reader.h): no image module loaded.
std::optional<Image> readPlainPng(const uint8_t* bytes, size_t size, const std::string& name,
                                  std::vector<Diagnostic>& problems) {
    PngPixels png;
    std::string error;
    auto broken = [&] {
        problems.push_back(
            problem(DiagnosticCode::TextureBadImage, name, "cannot decode image: " + error));
        return std::nullopt;
    };
    if (!readPngHeader(bytes, size, png.width, png.height, error)) return broken();
    if (!withinLimits(png.width, png.height, name, problems)) return std::nullopt;
    if (!readPng(bytes, size, png, error)) return broken();
    return toRgba(png.pixels, png.width, png.height, png.channels);
}

std::optional<Image> readOpened(const OpenedImage& input, const std::string& name,
                                std::vector<Diagnostic>& problems) {
    const LoomImageHeader& spec = input.spec;
    if (!withinLimits(spec.width, spec.height, name, problems)) return std::nullopt;
    if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0 || spec.channels > 16 ||
        spec.depth > 1) {
        problems.push_back(problem(DiagnosticCode::TextureBadImage, name,
                                   "unsupported image shape (" + std::to_string(spec.width) + "x" +
                                       std::to_string(spec.height) + ", " +
                                       std::to_string(spec.channels) + " channels)"));
        return std::nullopt;
    }
    std::vector<uint8_t> pixels(size_t(spec.width) * spec.height * spec.channels);
    char error[512] = "";
    if (!input.module->read(input.handle, pixels.data(), error, sizeof(error))) {
        problems.push_back(problem(DiagnosticCode::TextureBadImage, name,
                                   std::string("cannot decode image: ") + error));
        return std::nullopt;
    }
    return toRgba(pixels, spec.width, spec.height, spec.channels);
}

// The module's reader is picked by file extension; memory has none, so guess it from the magic.
// Files are decoded from memory too, so that no reader opens anything but the bytes given
// (a video or playlist reader could open other files); TGA has no magic, only its extension.
std::string formatHint(const uint8_t* bytes, size_t size, std::string_view extension = {}) {
    auto starts = [&](std::string_view magic) {
        return size >= magic.size() && std::memcmp(bytes, magic.data(), magic.size()) == 0;
    };
    if (starts("\x89PNG")) return "memory.png";
    if (starts("\xFF\xD8\xFF")) return "memory.jpg";
    if (starts("GIF8")) return "memory.gif";
    if (starts("BM")) return "memory.bmp";
    if (starts("#?RADIANCE") || starts("#?RGBE")) return "memory.hdr";
    if (starts("\x76\x2F\x31\x01")) return "memory.exr";
    if (starts("II*") || starts("MM")) return "memory.tif";
    if (size >= 12 && std::memcmp(bytes + 8, "WEBP", 4) == 0) return "memory.webp";
    if (extension == ".tga" || extension == ".TGA") return "memory.tga";
    return "memory.png";
}

// [SECTION] Cube maps
struct FaceBlock {
    int column, row;
    bool rotated;  // 180 degrees, as -Z in a vertical cross
};

// Face blocks in +X -X +Y -Y +Z -Z order. Both crosses have -X +Z +X in the middle row,
// +Y above +Z and -Y below it; the horizontal cross ends the row with -Z, the vertical one
// hangs -Z upside down under -Y. With these blocks cut out as they are, the faces follow
// the OpenGL cube-map convention.
constexpr std::array<FaceBlock, 6> kHorizontalCross{
    {{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {1, 1, false}, {3, 1, false}}};
constexpr std::array<FaceBlock, 6> kVerticalCross{
    {{2, 1, false}, {0, 1, false}, {1, 0, false}, {1, 2, false}, {1, 1, false}, {1, 3, true}}};

std::vector<Image> cutCross(const Image& cross, int size, const std::array<FaceBlock, 6>& blocks) {
    std::vector<Image> faces;
    for (const FaceBlock& block : blocks) {
        Image face{size, size, std::vector<uint8_t>(size_t(size) * size * 4)};
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                int sx = block.rotated ? size - 1 - x : x;
                int sy = block.rotated ? size - 1 - y : y;
                size_t src =
                    (size_t(block.row * size + sy) * cross.width + block.column * size + sx) * 4;
                std::memcpy(&face.rgba[(size_t(y) * size + x) * 4], &cross.rgba[src], 4);
            }
        }
        faces.push_back(std::move(face));
    }
    return faces;
}

std::array<float, 4> texel(const Image& image, int x, int y) {
    x = ((x % image.width) + image.width) % image.width;  // longitude wraps
    y = std::clamp(y, 0, image.height - 1);               // latitude does not
    const uint8_t* p = &image.rgba[(size_t(y) * image.width + x) * 4];
    return {float(p[0]), float(p[1]), float(p[2]), float(p[3])};
}

void sampleBilinear(const Image& image, float u, float v, uint8_t* out) {
    float x = u * image.width - 0.5f, y = v * image.height - 0.5f;
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - x0, fy = y - y0;
    auto a = texel(image, x0, y0), b = texel(image, x0 + 1, y0);
    auto c = texel(image, x0, y0 + 1), d = texel(image, x0 + 1, y0 + 1);
    for (int i = 0; i < 4; ++i) {
        float top = a[i] + (b[i] - a[i]) * fx, bottom = c[i] + (d[i] - c[i]) * fx;
        out[i] = uint8_t(std::lround(std::clamp(top + (bottom - top) * fy, 0.0f, 255.0f)));
    }
}

// Longitude 0 (the image's center column) looks down -Z, +X is a quarter turn to the right;
// the top row is +Y.
std::vector<Image> resampleEquirect(const Image& panorama) {
    const int size = std::max(1, panorama.height / 2);
    std::vector<Image> faces;
    for (int face = 0; face < 6; ++face) {
        Image image{size, size, std::vector<uint8_t>(size_t(size) * size * 4)};
        for (int y = 0; y < size; ++y) {
            for (int x = 0; x < size; ++x) {
                auto [dx, dy, dz] = cubeFaceDirection(face, 2.0f * (x + 0.5f) / size - 1.0f,
                                                      2.0f * (y + 0.5f) / size - 1.0f);
                float length = std::sqrt(dx * dx + dy * dy + dz * dz);
                float u = 0.5f + std::atan2(dx, -dz) / (2.0f * std::numbers::pi_v<float>);
                float v = 0.5f - std::asin(dy / length) / std::numbers::pi_v<float>;
                sampleBilinear(panorama, u, v, &image.rgba[(size_t(y) * size + x) * 4]);
            }
        }
        faces.push_back(std::move(image));
    }
    return faces;
}

std::string sizeText(const Image& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

std::optional<std::vector<Image>> facesFromOne(const Image& image, const std::string& path,
                                               std::vector<Diagnostic>& problems) {
    const int w = image.width, h = image.height;
    if (w * 3 == h * 4 && w % 4 == 0) return cutCross(image, w / 4, kHorizontalCross);
    if (w * 4 == h * 3 && w % 3 == 0) return cutCross(image, w / 3, kVerticalCross);
    if (w == h * 2) return resampleEquirect(image);
    problems.push_back(problem(DiagnosticCode::TextureBadCube, path,
                               "a cube map image must be a horizontal cross (4:3), a vertical "
                               "cross (3:4) or equirectangular (2:1); found " +
                                   sizeText(image)));
    return std::nullopt;
}

std::optional<std::vector<Image>> facesFromSix(const std::vector<std::string>& paths,
                                               std::vector<Diagnostic>& problems) {
    std::vector<Image> faces;
    for (const std::string& path : paths) {
        auto image = loadImage(path, problems);
        if (!image) return std::nullopt;
        faces.push_back(std::move(*image));
    }
    bool ok = true;
    std::string found;
    for (size_t i = 0; i < faces.size(); ++i) {
        ok = ok && faces[i].width == faces[i].height && faces[i].width == faces[0].width;
        found += (i ? ", " : "") + sizeText(faces[i]);
    }
    if (ok) return faces;
    problems.push_back(problem(DiagnosticCode::TextureBadCube, paths[0],
                               "the six faces of a cube map must be square and the same size; "
                               "found " +
                                   found));
    return std::nullopt;
}

Image solid(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    return Image{1, 1, {r, g, b, a}};
}

}  // namespace

// The direction through texel (s, t) of a face, s and t in -1..1 with t = -1 at the top row
// (OpenGL spec table "Selection of cube map images", inverted).
std::array<float, 3> cubeFaceDirection(int face, float s, float t) {
    switch (face) {
        case 0: return {1.0f, -t, -s};
        case 1: return {-1.0f, -t, s};
        case 2: return {s, 1.0f, t};
        case 3: return {s, -1.0f, -t};
        case 4: return {s, -t, 1.0f};
        default: return {-s, -t, -1.0f};
    }
}

// [SECTION] Public API
static std::optional<Image> decodeAs(const uint8_t* bytes, size_t size, const std::string& name,
                                     std::string_view extension,
                                     std::vector<Diagnostic>& problems) {
    if (bytes == nullptr || size == 0) {
        problems.push_back(problem(DiagnosticCode::TextureBadImage, name, "image has no data"));
        return std::nullopt;
    }
    if (isPlainPng(bytes, size)) return readPlainPng(bytes, size, name, problems);
    const ModuleLoad& load = imageModule();
    if (!load.module) {
        problems.push_back(
            problem(DiagnosticCode::TextureBadImage, name, "cannot decode image: " + load.error));
        return std::nullopt;
    }
    std::string hint = formatHint(bytes, size, extension);
    OpenedImage input{load.module, nullptr, {}};
    char error[512] = "";
    input.handle = load.module->open(bytes, size, hint.c_str(), &input.spec, error, sizeof(error));
    if (!input.handle) {
        problems.push_back(problem(DiagnosticCode::TextureBadImage, name,
                                   std::string("cannot decode image: ") + error));
        return std::nullopt;
    }
    return readOpened(input, name, problems);
}

std::optional<Image> loadImage(const std::string& path, std::vector<Diagnostic>& problems) {
    startup::Timed timed(startup::Part::Textures);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        problems.push_back(problem(DiagnosticCode::TextureNotFound, path, "image not found"));
        return std::nullopt;
    }
    std::optional<std::string> bytes =
        readContentFile(path, limits::kSceneFileBytes, "image", problems);
    if (!bytes) return std::nullopt;
    return decodeAs(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size(), path,
                    std::filesystem::path(path).extension().string(), problems);
}

std::optional<Image> decodeImage(const uint8_t* bytes, size_t size, const std::string& name,
                                 std::vector<Diagnostic>& problems) {
    startup::Timed timed(startup::Part::Textures);
    return decodeAs(bytes, size, name, {}, problems);
}

bool writePng(const std::string& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != size_t(image.width) * image.height * 4)
        return false;
    return writeRgbaPng(path, image.width, image.height, image.rgba.data());
}

std::shared_ptr<Texture> loadTexture(const std::string& path, ColorSpace colorSpace,
                                     std::vector<Diagnostic>& problems) {
    auto image = loadImage(path, problems);
    if (!image) return nullptr;
    auto texture = std::make_shared<Texture>();
    texture->path = path;
    texture->colorSpace = colorSpace;
    texture->faces.push_back(std::move(*image));
    return texture;
}

std::shared_ptr<Texture> loadCubeTexture(const std::vector<std::string>& paths,
                                         std::vector<Diagnostic>& problems) {
    std::optional<std::vector<Image>> faces;
    if (paths.size() == 1) {
        if (auto image = loadImage(paths[0], problems))
            faces = facesFromOne(*image, paths[0], problems);
    } else if (paths.size() == 6) {
        faces = facesFromSix(paths, problems);
    } else {
        problems.push_back(
            problem(DiagnosticCode::TextureBadCube, paths.empty() ? "" : paths[0],
                    "a cube map needs one image or six; found " + std::to_string(paths.size())));
    }
    if (!faces) return nullptr;
    auto texture = std::make_shared<Texture>();
    texture->path = paths[0];
    texture->kind = TextureKind::Cube;
    texture->faces = std::move(*faces);
    return texture;
}

std::shared_ptr<Texture> builtinTexture(const std::string& name, TextureKind kind) {
    std::optional<Image> pixel;
    if (name == "white") pixel = solid(255, 255, 255, 255);
    if (name == "black") pixel = solid(0, 0, 0, 255);
    if (name == "gray") pixel = solid(128, 128, 128, 255);
    if (name == "bump") pixel = solid(128, 128, 255, 255);
    if (!pixel) return nullptr;
    auto texture = std::make_shared<Texture>();
    texture->path = name;
    texture->kind = kind;
    texture->colorSpace = name == "bump" ? ColorSpace::Linear : ColorSpace::Srgb;
    texture->faces.assign(kind == TextureKind::Cube ? 6 : 1, *pixel);
    return texture;
}

}  // namespace loom
