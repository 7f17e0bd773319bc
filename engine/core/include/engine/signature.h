#pragma once
// A signature of what something shows (FNV-1a, 64 bits): the same inputs give the same value,
// so a result made from them (a shadow map, the truth view) is kept while the signature is
// unchanged.
//
//     loom::Signature s;
//     s.add(light.position);
//     s.text(material->path);
//     if (s.value == last) return;  // nothing it shows changed
#include <cstddef>
#include <cstdint>
#include <string>

namespace loom {

struct Signature {
    uint64_t value = 1469598103934665603ull;
    void bytes(const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) value = (value ^ p[i]) * 1099511628211ull;
    }
    // The bytes of a plain value (numbers, glm vectors and matrices).
    template <typename T>
    void add(const T& v) {
        bytes(&v, sizeof v);
    }
    void text(const std::string& s) {
        add(s.size());
        bytes(s.data(), s.size());
    }
};

}  // namespace loom
