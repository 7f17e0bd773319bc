#pragma once
// glTF accessors decoded: the one reading of componentType, normalized, byteStride and sparse
// blocks that the loader (what a mesh draws) and the validator (the data's checks, and what
// the loader already reports) share, so that what one reads the other does not call broken.
//
// Opening an accessor checks everything first — glTF 2.0's component types (5120 BYTE, 5121
// UNSIGNED_BYTE, 5122 SHORT, 5123 UNSIGNED_SHORT, 5125 UNSIGNED_INT, 5126 FLOAT; not 5124),
// a known type, a count that is not absurd, that the bufferView and buffer exist, that every
// element lies inside them at its stride, a sparse block of at least one element with
// unsigned indices inside the count — before any value is allocated (of the data it reads
// only a sparse block's indices, to check them); a failure says where (as a JSON pointer)
// and why:
//
//     gltf::AccessorProblem problem;
//     auto positions = gltf::readFloats(model, index, 3, problem);  // normalized if it says
//     if (!positions) report("accessor " + std::to_string(index) + ": " + problem.why);
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
struct Accessor;
}  // namespace tinygltf

namespace loom::gltf {

// Why an accessor cannot be read: the JSON pointer of the value at fault
// ("/accessors/3/componentType", "/bufferViews/1/byteStride"; empty when the accessor does
// not exist) and a sentence for the loader's message.
struct AccessorProblem {
    std::string pointer;
    std::string why;
};

// glTF 2.0's component types (KHR_mesh_quantization adds none; 5124 INT is WebGL's, not
// glTF's), and those of an index or a sparse block's index. The validator's schema allows
// these and no others.
inline constexpr std::array<int, 6> kComponentTypes{5120, 5121, 5122, 5123, 5125, 5126};
inline constexpr std::array<int, 3> kIndexComponentTypes{5121, 5123, 5125};
bool isComponentType(int componentType);
bool isIndexComponentType(int componentType);
// A stored integer as the accessor's normalized value (glTF 2.0 §3.11: max(c / 127, -1) for
// a signed byte, c / 255 for an unsigned one, ...); a float as it is.
double normalizedValue(double stored, int componentType);

// An accessor whose bytes were all checked: elements are read one at a time from tinygltf's
// buffers (a large accessor is never copied), its sparse substitutions applied.
class AccessorData {
public:
    // `components`: the number an element must have (0: any), checked in its turn.
    static std::optional<AccessorData> open(const tinygltf::Model& model, int index,
                                            AccessorProblem& problem, int components = 0);

    size_t count = 0;
    int components = 0;
    int componentType = 0;
    bool normalized = false;

    // Element `i`'s components as stored (integers as integers), and as used (normalized
    // when the accessor says so).
    void readStored(size_t i, double* out) const;
    void read(size_t i, double* out) const;
    // Every element's components as used, `count * components` of them.
    std::vector<double> readAll() const;

private:
    bool openBase(const tinygltf::Model& model, const tinygltf::Accessor& accessor, int index,
                  AccessorProblem& problem);
    bool openSparse(const tinygltf::Model& model, const tinygltf::Accessor& accessor, int index,
                    AccessorProblem& problem);
    const uint8_t* element(size_t i) const;

    const uint8_t* mFirst = nullptr;  // no bufferView: zeros (glTF 2.0 §3.6.2.3)
    size_t mStride = 0, mComponentSize = 0;
    std::map<size_t, const uint8_t*> mSparse;  // element -> its substitute's bytes
};

// All of an accessor's values, `components` to an element, as used (normalized when it says).
std::optional<std::vector<double>> readFloats(const tinygltf::Model& model, int index,
                                              int components, AccessorProblem& problem);

// An index accessor's values, as used (normalized when it says, then truncated): SCALAR, of
// an unsigned integer type ("must hold unsigned integers" otherwise).
std::optional<std::vector<uint32_t>> readIndices(const tinygltf::Model& model, int index,
                                                 AccessorProblem& problem);

}  // namespace loom::gltf
