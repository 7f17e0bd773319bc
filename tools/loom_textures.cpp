// `loom textures [OUTDIR]`: writes the content's procedural textures (docs/textures.md).
// Everything is computed from fixed seeds with integer hashing, so every run writes the same
// bytes. The 2D textures tile; the sky is a function of direction, so it is seamless.
#include <engine/image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "commands.h"

namespace loom::tools {

namespace {

constexpr int kSize = 512;  // every 2D texture is kSize x kSize
constexpr int kSkyFace = 256;

using Rgba = std::array<uint8_t, 4>;

// [SECTION] Noise
// A 32-bit integer mixer (Wellons' lowbias32): the same bits on every platform, unlike the
// standard library's distributions.
uint32_t mixBits(uint32_t h) {
    h ^= h >> 16;
    h *= 0x7feb352dU;
    h ^= h >> 15;
    h *= 0x846ca68bU;
    h ^= h >> 16;
    return h;
}

uint32_t hash(int x, int y, int z, uint32_t seed) {
    uint32_t h = mixBits(seed * 0x9E3779B9U + uint32_t(x));
    h = mixBits(h ^ (uint32_t(y) * 0x85EBCA77U));
    return mixBits(h ^ (uint32_t(z) * 0xC2B2AE3DU));
}

// The top 24 bits of a hash as a float in [0, 1).
float unit(uint32_t h) {
    return float(h >> 8) * (1.0f / 16777216.0f);
}

float random01(int x, int y, uint32_t seed) {
    return unit(hash(x, y, 0, seed));
}

int wrap(int i, int n) {
    return ((i % n) + n) % n;
}
float fade(float t) {
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

// Value noise, 0..1, on a lattice of periodX x periodY cells over the unit square: it tiles.
float tiledNoise(glm::vec2 uv, int periodX, int periodY, uint32_t seed) {
    float x = uv.x * float(periodX), y = uv.y * float(periodY);
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = fade(x - float(x0)), fy = fade(y - float(y0));
    auto at = [&](int dx, int dy) {
        return random01(wrap(x0 + dx, periodX), wrap(y0 + dy, periodY), seed);
    };
    float top = std::lerp(at(0, 0), at(1, 0), fx), bottom = std::lerp(at(0, 1), at(1, 1), fx);
    return std::lerp(top, bottom, fy);
}

// Octaves of tiledNoise, each at twice the frequency and half the amplitude; 0..1.
float tiledFbm(glm::vec2 uv, int period, int octaves, uint32_t seed) {
    float sum = 0.0f, amplitude = 1.0f, total = 0.0f;
    for (int i = 0; i < octaves; ++i) {
        sum += amplitude * tiledNoise(uv, period << i, period << i, seed + uint32_t(i));
        total += amplitude;
        amplitude *= 0.5f;
    }
    return sum / total;
}

// Value noise in 3D (for the sky, which needs no tiling), 0..1.
float noise3(glm::vec3 p, uint32_t seed) {
    glm::vec3 cell = glm::floor(p);
    int x0 = int(cell.x), y0 = int(cell.y), z0 = int(cell.z);
    glm::vec3 f = p - cell;
    float fx = fade(f.x), fy = fade(f.y), fz = fade(f.z);
    auto layer = [&](int dz) {
        auto at = [&](int dx, int dy) { return unit(hash(x0 + dx, y0 + dy, z0 + dz, seed)); };
        return std::lerp(std::lerp(at(0, 0), at(1, 0), fx), std::lerp(at(0, 1), at(1, 1), fx), fy);
    };
    return std::lerp(layer(0), layer(1), fz);
}

float fbm3(glm::vec3 p, int octaves, uint32_t seed) {
    float sum = 0.0f, amplitude = 1.0f, total = 0.0f;
    for (int i = 0; i < octaves; ++i) {
        sum += amplitude * noise3(p, seed + uint32_t(i));
        total += amplitude;
        amplitude *= 0.5f;
        p *= 2.03f;  // not exactly 2, so octave lattices do not line up
    }
    return sum / total;
}

// [SECTION] Fields and images
// A scalar image (height), read with wrap-around so derivatives tile.
struct Field {
    int width = 0, height = 0;
    std::vector<float> values;
    float at(int x, int y) const {
        return values[size_t(wrap(y, height)) * width + wrap(x, width)];
    }
};

// The texel centre of (x, y) in 0..1 texture coordinates.
glm::vec2 texelUv(int x, int y, int size) {
    return {(float(x) + 0.5f) / float(size), (float(y) + 0.5f) / float(size)};
}

uint8_t toByte(float value) {
    return uint8_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f));
}

Rgba toRgba(glm::vec3 color, float alpha) {
    return {toByte(color.r), toByte(color.g), toByte(color.b), toByte(alpha)};
}

Image paint(int width, int height, const std::function<Rgba(int, int)>& texel) {
    Image image{width, height, std::vector<uint8_t>(size_t(width) * height * 4)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            std::copy_n(texel(x, y).data(), 4, &image.rgba[(size_t(y) * width + x) * 4]);
    return image;
}

Field sampleField(int size, const std::function<float(int, int)>& value) {
    Field field{size, size, std::vector<float>(size_t(size) * size)};
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) field.values[size_t(y) * size + x] = value(x, y);
    return field;
}

Image grayImage(const Field& field) {
    return paint(field.width, field.height, [&](int x, int y) {
        uint8_t v = toByte(field.at(x, y));
        return Rgba{v, v, v, 255};
    });
}

// 8-bit tangent-space normal, 128 = 0 (decoded as (byte - 128) / 127 by loom_unpackNormal).
uint8_t normalByte(float c) {
    return uint8_t(std::lround(std::clamp(c * 127.0f + 128.0f, 0.0f, 255.0f)));
}

// Tangent space as glTF and the engine (mesh.cpp) define it: +X along +U (right), +Y up the
// image (image rows run down, along +V), +Z out. `depth` is the height of 1.0 in texels.
// With Alpha::Height the alpha holds the height itself (for parallax: thesis fig. 8.4's
// "Normal Map (RGB) Height (A)"); otherwise it is opaque.
enum class Alpha { Opaque, Height };

Image normalMap(const Field& height, float depth, Alpha alpha = Alpha::Opaque) {
    return paint(height.width, height.height, [&](int x, int y) {
        float dhdx = (height.at(x + 1, y) - height.at(x - 1, y)) * 0.5f * depth;
        float dhdRow = (height.at(x, y + 1) - height.at(x, y - 1)) * 0.5f * depth;
        glm::vec3 n = glm::normalize(glm::vec3(-dhdx, dhdRow, 1.0f));
        uint8_t a = alpha == Alpha::Height ? toByte(height.at(x, y)) : uint8_t(255);
        return Rgba{normalByte(n.x), normalByte(n.y), normalByte(n.z), a};
    });
}

// A bevelled step: 0 at the groove edge (d = 0), 1 once `width` texels in, rounded on top.
float bevel(float d, float width) {
    float t = std::clamp(d / width, 0.0f, 1.0f);
    return 1.0f - (1.0f - t) * (1.0f - t);
}

// [SECTION] Bricks
// Running bond: 8 courses of 3 bricks, odd courses shifted half a brick. 512 / 3 is not a
// whole number of texels, which is fine: the layout is computed in continuous coordinates.
constexpr int kBrickRows = 8, kBrickColumns = 3;
constexpr float kMortar = 6.0f;  // joint width in texels

struct BrickHit {
    int id;      // brick index, unique within the tile
    float edge;  // texels from the brick's face edge; negative in the mortar
};

BrickHit brickAt(glm::vec2 uv) {
    // Wobble the joints a little so the courses are not ruled lines.
    glm::vec2 wobble{tiledFbm(uv, 8, 3, 11) - 0.5f, tiledFbm(uv, 8, 3, 12) - 0.5f};
    glm::vec2 p = uv * float(kSize) + wobble * 4.0f;
    const float rowHeight = float(kSize) / kBrickRows, columnWidth = float(kSize) / kBrickColumns;
    int row = int(std::floor(p.y / rowHeight));
    float x = p.x + (wrap(row, kBrickRows) % 2 ? 0.5f * columnWidth : 0.0f);
    int column = int(std::floor(x / columnWidth));
    float lx = x - float(column) * columnWidth, ly = p.y - float(row) * rowHeight;
    float edge = std::min({lx, columnWidth - lx, ly, rowHeight - ly}) - 0.5f * kMortar;
    float chips = 2.5f * std::max(0.0f, tiledFbm(uv, 16, 3, 13) - 0.55f) / 0.45f;
    return {wrap(row, kBrickRows) * kBrickColumns + wrap(column, kBrickColumns), edge - chips};
}

float brickHeight(glm::vec2 uv) {
    BrickHit hit = brickAt(uv);
    float mortar = 0.06f + 0.10f * tiledFbm(uv, 64, 3, 21);
    float face = 1.0f - 0.06f * tiledFbm(uv, 16, 4, 22) - 0.03f * random01(hit.id, 0, 23);
    return std::lerp(mortar, face, bevel(hit.edge, 5.0f));
}

glm::vec3 brickBaseColor(int id) {
    float tone = random01(id, 0, 31), shade = random01(id, 0, 32);
    glm::vec3 color =
        glm::mix(glm::vec3(0.58f, 0.29f, 0.21f), glm::vec3(0.50f, 0.25f, 0.19f), tone);
    if (random01(id, 0, 33) < 0.12f) color = glm::vec3(0.34f, 0.19f, 0.16f);  // over-fired
    return color * (0.84f + 0.28f * shade);
}

// Small round pits: at most one per 16-texel cell, kept inside its cell, in a third of them.
float pits(glm::vec2 uv, uint32_t seed) {
    const int cells = kSize / 16;
    glm::vec2 p = uv * float(cells);
    glm::ivec2 cell{int(std::floor(p.x)), int(std::floor(p.y))};
    if (random01(cell.x, cell.y, seed) > 0.33f) return 0.0f;
    float radius = (0.8f + 1.2f * random01(cell.x, cell.y, seed + 1)) / 16.0f;
    glm::vec2 centre{random01(cell.x, cell.y, seed + 2), random01(cell.x, cell.y, seed + 3)};
    centre = glm::vec2(cell) + radius + centre * (1.0f - 2.0f * radius);
    return std::clamp((radius - glm::distance(p, centre)) * 16.0f + 0.5f, 0.0f, 1.0f);
}

// Sand and clay grain: fine noise plus a few dark pits.
float grain(glm::vec2 uv, uint32_t seed) {
    return 1.0f + 0.10f * (tiledNoise(uv, 170, 170, seed) - 0.5f) - 0.22f * pits(uv, seed + 1);
}

Rgba brickColor(glm::vec2 uv) {
    BrickHit hit = brickAt(uv);
    float mottle = 0.86f + 0.28f * tiledFbm(uv, 16, 4, 41);
    glm::vec3 brick = brickBaseColor(hit.id) * mottle * grain(uv, 42);
    glm::vec3 mortar = glm::vec3(0.62f, 0.60f, 0.55f) * (0.84f + 0.22f * tiledFbm(uv, 64, 3, 43));
    mortar *= grain(uv, 46);
    float isBrick = std::clamp(hit.edge + 0.5f, 0.0f, 1.0f);
    float brickGloss =
        (0.5f + 0.2f * random01(hit.id, 0, 44)) * (0.95f + 0.1f * tiledFbm(uv, 32, 2, 45));
    float gloss = std::lerp(0.15f, brickGloss, isBrick);
    brick *= std::lerp(0.92f, 1.0f, bevel(hit.edge, 3.0f));  // a little dirt on the arrises
    return toRgba(glm::mix(mortar, brick, isBrick), gloss);
}

// [SECTION] Flagstones
// A periodic Voronoi diagram: one jittered point per cell of a kStoneCells^2 grid; each
// texel belongs to its nearest point, and the gap runs along the cell borders.
constexpr int kStoneCells = 5;
constexpr float kStoneGap = 6.0f;  // texels

glm::vec2 stonePoint(int cx, int cy) {
    int i = wrap(cx, kStoneCells), j = wrap(cy, kStoneCells);
    glm::vec2 jitter{0.12f + 0.76f * random01(i, j, 51), 0.12f + 0.76f * random01(i, j, 52)};
    return (glm::vec2(float(cx), float(cy)) + jitter) / float(kStoneCells);
}

struct StoneHit {
    int id;
    glm::vec2 centre;  // the stone's Voronoi point (unwrapped, near uv)
    float edge;        // texels from the stone's edge; negative in the gap
};

// Nearest point, then the exact distance to its cell border: the nearest bisector plane.
StoneHit stoneAt(glm::vec2 uv) {
    glm::vec2 wobble{tiledFbm(uv, 8, 4, 53) - 0.5f, tiledFbm(uv, 8, 4, 54) - 0.5f};
    glm::vec2 p = uv + wobble * 0.035f;
    glm::ivec2 home{int(std::floor(p.x * kStoneCells)), int(std::floor(p.y * kStoneCells))};
    glm::ivec2 best = home;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            glm::ivec2 c = home + glm::ivec2(dx, dy);
            if (glm::distance(p, stonePoint(c.x, c.y)) <
                glm::distance(p, stonePoint(best.x, best.y)))
                best = c;
        }
    glm::vec2 a = stonePoint(best.x, best.y);
    float border = 1e9f;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            if (dx == 0 && dy == 0) continue;
            glm::vec2 b = stonePoint(best.x + dx, best.y + dy);
            border = std::min(border, glm::dot(0.5f * (a + b) - p, glm::normalize(b - a)));
        }
    int id = wrap(best.y, kStoneCells) * kStoneCells + wrap(best.x, kStoneCells);
    return {id, a, border * float(kSize) - 0.5f * kStoneGap};
}

float stoneHeight(glm::vec2 uv) {
    StoneHit hit = stoneAt(uv);
    float gap = 0.05f + 0.15f * tiledFbm(uv, 32, 3, 61);
    glm::vec2 tiltDirection{random01(hit.id, 0, 62) - 0.5f, random01(hit.id, 0, 63) - 0.5f};
    float tilt = glm::dot(uv - hit.centre, tiltDirection) * 0.4f;
    float face = 0.86f + 0.06f * random01(hit.id, 0, 64) + tilt + 0.08f * tiledFbm(uv, 8, 5, 65);
    return std::lerp(gap, std::clamp(face, 0.0f, 1.0f), bevel(hit.edge, 7.0f));
}

glm::vec3 stoneBaseColor(int id) {
    const std::array<glm::vec3, 3> palette{glm::vec3(0.55f, 0.53f, 0.49f),
                                           glm::vec3(0.60f, 0.55f, 0.47f),
                                           glm::vec3(0.49f, 0.50f, 0.51f)};
    glm::vec3 color = palette[hash(id, 0, 0, 71) % palette.size()];
    return color * (0.80f + 0.30f * random01(id, 0, 72));
}

Rgba stoneColor(glm::vec2 uv) {
    StoneHit hit = stoneAt(uv);
    float mottle = 0.82f + 0.30f * tiledFbm(uv, 8, 5, 73);
    glm::vec3 stone = stoneBaseColor(hit.id) * mottle * grain(uv, 74);
    glm::vec3 gap = glm::vec3(0.22f, 0.19f, 0.15f) * (0.75f + 0.5f * tiledFbm(uv, 32, 3, 75));
    float isStone = std::clamp(hit.edge + 0.5f, 0.0f, 1.0f);
    float stoneGloss =
        (0.5f + 0.2f * random01(hit.id, 0, 76)) * (0.92f + 0.16f * tiledFbm(uv, 16, 3, 77));
    return toRgba(glm::mix(gap, stone * std::lerp(0.8f, 1.0f, bevel(hit.edge, 4.0f)), isStone),
                  std::lerp(0.15f, stoneGloss, isStone));
}

// [SECTION] Brushed metal
// Streaks along U: noise with few lattice cells across and one per texel row down.
float brushStreaks(glm::vec2 uv) {
    return 0.45f * tiledNoise(uv, 3, kSize, 81) + 0.30f * tiledNoise(uv, 7, kSize / 2, 82) +
           0.15f * tiledNoise(uv, 16, kSize, 83) + 0.10f * tiledNoise(uv, 2, kSize / 8, 84);
}

// One texel row in ten carries a bright scratch that fades in and out along U.
float brushScratch(glm::vec2 uv) {
    float r = random01(int(std::floor(uv.y * kSize)), 0, 86);
    if (r < 0.9f) return 0.0f;
    float along = tiledNoise(uv + glm::vec2(7.0f * r, 0.0f), 5, 1, 87);
    return (r - 0.9f) / 0.1f * std::clamp(2.0f * along - 0.6f, 0.0f, 1.0f);
}

float metalHeight(glm::vec2 uv) {
    return brushStreaks(uv) - 0.3f * brushScratch(uv);
}

Rgba metalColor(glm::vec2 uv) {
    float streak = brushStreaks(uv) - 0.5f;
    float cloud = tiledFbm(uv, 4, 3, 85) - 0.5f;
    float gray = 0.60f + 0.16f * streak + 0.05f * cloud + 0.07f * brushScratch(uv);
    return toRgba(gray * glm::vec3(0.98f, 0.99f, 1.01f), 0.80f + 0.08f * streak);
}

// [SECTION] Ship hull
// Plates of 128 x 128 texels in staggered courses, some split in two or four or given an
// access hatch; the panel lines are grooves, with rivets along the plate borders.
constexpr float kPlate = 128.0f;

struct PanelHit {
    int id;       // panel index, for per-panel tint
    float edge;   // texels to the nearest panel line
    float rivet;  // texels to the nearest rivet centre
};

float rivetDistance(glm::vec2 local) {
    auto along = [](float t) {
        return std::abs(t - (std::round((t - 8.0f) / 16.0f) * 16.0f + 8.0f));
    };
    auto across = [](float t) {
        return std::min(std::abs(t - 6.0f), std::abs(t - (kPlate - 6.0f)));
    };
    float vertical = std::hypot(across(local.x), along(local.y));
    float horizontal = std::hypot(along(local.x), across(local.y));
    return std::min(vertical, horizontal);
}

// How a plate is divided into panels: split lines (in plate texels, < 0 for none) and an
// inset access hatch (its margin, < 0 for none).
struct PlateSplit {
    float x = -1.0f, y = -1.0f, hatch = -1.0f;
};

PlateSplit plateSplit(int plate) {
    uint32_t h = hash(plate, 0, 0, 91);
    float at = kPlate * std::array{0.375f, 0.5f, 0.625f}[(h >> 8) % 3];
    float hatch = 22.0f + 12.0f * float((h >> 12) % 2);
    const PlateSplit none, columns{at, -1.0f, -1.0f}, rows{-1.0f, at, -1.0f};
    const PlateSplit hatched{-1.0f, -1.0f, hatch}, quarters{64.0f, 64.0f, -1.0f};
    const std::array<PlateSplit, 8> kinds{none, none, columns, columns,
                                          rows, rows, hatched, quarters};
    return kinds[h % 8];
}

// Signed distance to the hatch outline: negative inside the hatch.
float hatchDistance(glm::vec2 local, float margin) {
    glm::vec2 q = glm::abs(local - 0.5f * kPlate) - glm::vec2(0.5f * kPlate - margin);
    return glm::length(glm::max(q, 0.0f)) + std::min(std::max(q.x, q.y), 0.0f);
}

float splitDistance(glm::vec2 local, const PlateSplit& split) {
    float d = 1e9f;
    if (split.x >= 0.0f) d = std::min(d, std::abs(local.x - split.x));
    if (split.y >= 0.0f) d = std::min(d, std::abs(local.y - split.y));
    if (split.hatch >= 0.0f) d = std::min(d, std::abs(hatchDistance(local, split.hatch)));
    return d;
}

int splitRegion(glm::vec2 local, const PlateSplit& split) {
    bool right = split.x >= 0.0f && local.x >= split.x;
    bool lower = split.y >= 0.0f && local.y >= split.y;
    bool hatch = split.hatch >= 0.0f && hatchDistance(local, split.hatch) < 0.0f;
    return int(right) + 2 * int(lower) + 4 * int(hatch);
}

PanelHit panelAt(glm::vec2 uv) {
    glm::vec2 p = uv * float(kSize);
    int row = int(std::floor(p.y / kPlate)), courses = int(kSize / kPlate);
    float x = p.x + (row % 2 ? 0.5f * kPlate : 0.0f);
    int column = int(std::floor(x / kPlate));
    glm::vec2 local{x - float(column) * kPlate, p.y - float(row) * kPlate};
    int plate = row * courses + wrap(column, courses);
    PlateSplit split = plateSplit(plate);
    float border = std::min({local.x, kPlate - local.x, local.y, kPlate - local.y});
    return {plate * 8 + splitRegion(local, split), std::min(border, splitDistance(local, split)),
            rivetDistance(local)};
}

float shipHeight(glm::vec2 uv) {
    PanelHit hit = panelAt(uv);
    float plate = 0.8f - 0.02f * random01(hit.id, 0, 92);
    float rivet = 0.2f * std::max(0.0f, 1.0f - (hit.rivet / 2.2f) * (hit.rivet / 2.2f));
    return plate * std::clamp((hit.edge - 0.8f) / 1.6f, 0.0f, 1.0f) + rivet;
}

// Where the player colour shows: two stripes across the hull and a roundel (ring and disc).
float playerMask(glm::vec2 uv) {
    glm::vec2 p = uv * float(kSize);
    auto inside = [](float d) { return std::clamp(0.5f - d, 0.0f, 1.0f); };  // 1-texel edge
    float wide = inside(std::abs(p.y - 300.0f) - 14.0f);
    float thin = inside(std::abs(p.y - 328.0f) - 4.0f);
    float r = glm::distance(p, glm::vec2(192.0f, 128.0f));
    float roundel = std::max(inside(std::abs(r - 44.0f) - 6.0f), inside(r - 26.0f));
    return std::max({wide, thin, roundel});
}

Rgba shipColor(glm::vec2 uv) {
    PanelHit hit = panelAt(uv);
    float grime = tiledFbm(uv, 8, 5, 93);
    glm::vec3 paint = glm::vec3(0.64f, 0.66f, 0.68f) * (0.94f + 0.10f * random01(hit.id, 0, 94));
    paint *=
        0.88f + 0.16f * grime - 0.10f * std::clamp(1.0f - (hit.edge - 2.0f) / 6.0f, 0.0f, 1.0f);
    float line = std::clamp((hit.edge - 0.8f) / 1.6f, 0.0f, 1.0f);  // 0 in the groove
    glm::vec3 color = glm::mix(glm::vec3(0.18f, 0.19f, 0.20f), paint, line);
    float mask = playerMask(uv);
    color = glm::mix(color, glm::vec3(0.86f) * (0.94f + 0.08f * grime), mask * line);
    return toRgba(color, mask * line);  // the panel lines stay dark through the stripes
}

// [SECTION] Sky
// Face blocks of a horizontal cross and each face's texel directions, exactly as
// engine/core/src/image.cpp cuts them (-X +Z +X -Z across the middle, +Y above +Z, -Y below; GL's
// cube-map face orientation with t = -1 at a face's top row).
constexpr std::array<glm::ivec2, 6> kCrossBlocks{
    {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}}};  // +X -X +Y -Y +Z -Z

glm::vec3 faceDirection(int face, float s, float t) {
    auto [x, y, z] = cubeFaceDirection(face, s, t);
    return {x, y, z};
}

// The sun: about 37 degrees up, 30 degrees to the right of -Z (a glTF camera's view).
const glm::vec3 kSunDirection = glm::normalize(glm::vec3(0.45f, 0.70f, -0.80f));

float skyClouds(glm::vec3 d) {
    if (d.y <= 0.0f) return 0.0f;
    glm::vec2 plane = glm::vec2(d.x, d.z) / (d.y + 0.12f);  // a cloud layer overhead
    float n = fbm3(glm::vec3(plane.x * 1.6f, 0.0f, plane.y * 1.6f), 5, 101);
    float horizonFade = std::clamp(d.y / 0.15f, 0.0f, 1.0f);
    return 0.35f * std::clamp((n - 0.52f) / 0.2f, 0.0f, 1.0f) * horizonFade;
}

// Warm at the horizon, pale a little above it, deep blue overhead.
glm::vec3 skyAbove(float up) {
    const glm::vec3 horizon{0.96f, 0.76f, 0.56f}, pale{0.66f, 0.75f, 0.86f};
    const glm::vec3 zenith{0.20f, 0.40f, 0.78f};
    glm::vec3 low = glm::mix(horizon, pale, glm::smoothstep(0.0f, 0.3f, up));
    return glm::mix(low, zenith, glm::smoothstep(0.1f, 1.0f, up));
}

glm::vec3 groundBelow(float down) {
    const glm::vec3 haze{0.74f, 0.64f, 0.54f}, ground{0.27f, 0.25f, 0.22f};
    glm::vec3 color = glm::mix(haze, ground, std::clamp(down / 0.08f, 0.0f, 1.0f));
    return color * (1.0f - 0.25f * down);  // darker towards the nadir
}

glm::vec3 skyColor(glm::vec3 d) {
    d = glm::normalize(d);
    glm::vec3 color = d.y >= 0.0f ? skyAbove(d.y) : groundBelow(-d.y);
    glm::vec3 cloud = glm::mix(glm::vec3(1.0f, 0.88f, 0.76f), glm::vec3(0.97f, 0.96f, 0.95f),
                               std::clamp(d.y / 0.4f, 0.0f, 1.0f));  // warmer low down
    color = glm::mix(color, cloud, skyClouds(d));
    float angle = std::acos(std::clamp(glm::dot(d, kSunDirection), -1.0f, 1.0f));
    float disc = std::clamp((0.045f - angle) / 0.012f, 0.0f, 1.0f);
    float glow = 0.35f * std::exp(-angle * 5.0f) + 0.25f * std::exp(-angle * 25.0f);
    color += glow * glm::vec3(1.0f, 0.85f, 0.6f);
    return glm::mix(color, glm::vec3(1.0f, 0.98f, 0.92f), disc);
}

Image skyCross() {
    Image cross{4 * kSkyFace, 3 * kSkyFace,
                std::vector<uint8_t>(size_t(12) * kSkyFace * kSkyFace * 4)};
    for (int face = 0; face < 6; ++face) {
        for (int y = 0; y < kSkyFace; ++y) {
            for (int x = 0; x < kSkyFace; ++x) {
                float s = 2.0f * (float(x) + 0.5f) / kSkyFace - 1.0f;
                float t = 2.0f * (float(y) + 0.5f) / kSkyFace - 1.0f;
                Rgba texel = toRgba(skyColor(faceDirection(face, s, t)), 1.0f);
                int cx = kCrossBlocks[face].x * kSkyFace + x,
                    cy = kCrossBlocks[face].y * kSkyFace + y;
                std::copy_n(texel.data(), 4, &cross.rgba[(size_t(cy) * cross.width + cx) * 4]);
            }
        }
    }
    return cross;
}

// [SECTION] Command
struct TextureFile {
    std::string name;
    std::function<Image()> make;
};

Image tiled(const std::function<Rgba(glm::vec2)>& texel) {
    return paint(kSize, kSize, [&](int x, int y) { return texel(texelUv(x, y, kSize)); });
}

Field tiledField(const std::function<float(glm::vec2)>& value) {
    return sampleField(kSize, [&](int x, int y) { return value(texelUv(x, y, kSize)); });
}

std::vector<TextureFile> textureFiles() {
    return {
        {"brick-color.png", [] { return tiled(brickColor); }},
        {"brick-normal.png",
         [] { return normalMap(tiledField(brickHeight), 6.0f, Alpha::Height); }},
        {"brick-height.png", [] { return grayImage(tiledField(brickHeight)); }},
        {"stone-color.png", [] { return tiled(stoneColor); }},
        {"stone-normal.png",
         [] { return normalMap(tiledField(stoneHeight), 8.0f, Alpha::Height); }},
        {"stone-height.png", [] { return grayImage(tiledField(stoneHeight)); }},
        {"brushed-metal.png", [] { return tiled(metalColor); }},
        {"brushed-metal-normal.png", [] { return normalMap(tiledField(metalHeight), 0.3f); }},
        {"ship-color.png", [] { return tiled(shipColor); }},
        {"ship-normal.png", [] { return normalMap(tiledField(shipHeight), 3.0f); }},
        {"sky-cross.png", skyCross},
    };
}

// Relative to the working folder when the file is inside it, as given otherwise.
std::string displayPath(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::path cwd = std::filesystem::current_path(ec);
    std::filesystem::path full = std::filesystem::absolute(path, ec).lexically_normal();
    std::filesystem::path relative = full.lexically_relative(cwd);
    if (ec || relative.empty() || *relative.begin() == "..") return path.string();
    return relative.string();
}

int writeTextures(const std::string& outDir) {
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (ec || !std::filesystem::is_directory(outDir)) {
        std::cerr << "loom textures: cannot create the output folder " << outDir
                  << (ec ? ": " + ec.message() : std::string()) << '\n';
        return 1;
    }
    for (const TextureFile& file : textureFiles()) {
        std::filesystem::path path = std::filesystem::path(outDir) / file.name;
        Image image = file.make();
        if (!writePng(path.string(), image)) {
            std::cerr << "loom textures: cannot write " << path.string() << '\n';
            return 1;
        }
        std::cout << "wrote " << displayPath(path) << " (" << image.width << "x" << image.height
                  << ")\n";
    }
    return 0;
}

}  // namespace

Run addTextures(CLI::App& app) {
    auto outDir = std::make_shared<std::string>(contentPath("textures"));
    auto* cmd = app.add_subcommand("textures",
                                   "Generate the content's procedural textures "
                                   "(brick, stone, brushed metal, ship hull, sky) "
                                   "as PNGs.");
    cmd->add_option("outdir", *outDir,
                    "folder to write into (default: the source tree's "
                    "content/textures)");
    return [outDir] { return writeTextures(*outDir); };
}

}  // namespace loom::tools
