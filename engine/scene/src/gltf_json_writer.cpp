// The canonical glTF text layout (gltf_json.h, docs/scene-files.md): reading a document
// with its numbers' texts, and writing it back as tools/content/make_scenes.py does.
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "gltf_json.h"

namespace loom::gltfjson {

namespace {

// [SECTION] Reading
// nlohmann's DOM parser, except that a number with a fraction or an exponent keeps its text.
class TextKeepingSax : public nlohmann::json_sax<Json> {
public:
    explicit TextKeepingSax(int maxDepth) : mMaxDepth(size_t(maxDepth)) {}

    Json root;
    std::string why;

    bool null() override { return put(nullptr); }
    bool boolean(bool v) override { return put(v); }
    bool number_integer(number_integer_t v) override { return put(v); }
    bool number_unsigned(number_unsigned_t v) override { return put(v); }
    bool number_float(number_float_t, const string_t& text) override {
        return put(Json::binary(std::vector<std::uint8_t>(text.begin(), text.end()), kNumberText));
    }
    bool string(string_t& v) override { return put(v); }
    bool binary(binary_t&) override { return false; }  // never in JSON text
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool key(string_t& k) override {
        mKey = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&,
                     const nlohmann::detail::exception& e) override {
        why = e.what();
        return false;
    }

private:
    // The stack holds the open containers; a value goes into the innermost. Only the
    // innermost grows, so pointers to the outer ones stay valid.
    Json* place(Json value) {
        if (mStack.empty()) {
            root = std::move(value);
            return &root;
        }
        Json& top = *mStack.back();
        if (top.is_array()) {
            top.push_back(std::move(value));
            return &top.back();
        }
        return &(top[mKey] = std::move(value));
    }
    bool put(Json value) {
        place(std::move(value));
        return true;
    }
    bool open(Json container) {
        if (mStack.size() >= mMaxDepth) {
            why = "arrays and objects nest deeper than " + std::to_string(mMaxDepth) + " levels";
            return false;
        }
        mStack.push_back(place(std::move(container)));
        return true;
    }
    bool close() {
        mStack.pop_back();
        return true;
    }

    size_t mMaxDepth;
    std::vector<Json*> mStack;
    std::string mKey;
};

// [SECTION] Writing
bool isNumberText(const Json& value) {
    return value.is_binary() && value.get_binary().has_subtype() &&
           value.get_binary().subtype() == kNumberText;
}

std::string_view numberText(const Json& value) {
    const auto& bytes = value.get_binary();
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// Python's repr of a float: the shortest digits, fixed from 1e-4 up to 1e16, else
// scientific with a two-digit exponent at least.
template <typename Float>
std::string pythonText(Float value) {
    if (value == 0) return std::signbit(value) ? "-0.0" : "0.0";
    char buffer[64];
    auto end = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
    std::string text(buffer, end.ptr);  // "-d.ddde+XX"
    size_t e = text.find('e');
    int exponent = std::atoi(text.c_str() + e + 1);
    std::string sign = text[0] == '-' ? "-" : "";
    std::string digits = text.substr(sign.size(), e - sign.size());
    digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
    if (exponent < -4 || exponent >= 16) {
        std::string mantissa = digits.substr(0, 1);
        if (digits.size() > 1) mantissa += "." + digits.substr(1);
        std::string power = std::to_string(std::abs(exponent));
        if (power.size() < 2) power = "0" + power;
        return sign + mantissa + (exponent < 0 ? "e-" : "e+") + power;
    }
    if (exponent < 0) return sign + "0." + std::string(size_t(-exponent - 1), '0') + digits;
    size_t whole = size_t(exponent) + 1;
    if (digits.size() <= whole)
        return sign + digits + std::string(whole - digits.size(), '0') + ".0";
    return sign + digits.substr(0, whole) + "." + digits.substr(whole);
}

class Writer {
public:
    std::string out;
    std::string why;

    bool value(const Json& v, int depth, const std::string& pointer) {
        if (v.is_object()) return object(v, depth, pointer);
        if (v.is_array()) return array(v, depth, pointer);
        if (isNumberText(v)) return numberTextValue(v, pointer);
        if (v.is_number_float()) return floatValue(v.get<double>(), pointer);
        if (v.is_string()) return stringValue(v, pointer);
        if (v.is_binary()) return fail(pointer, "holds binary data");
        out += v.dump();  // null, true, false, integers
        return true;
    }

private:
    bool fail(const std::string& pointer, const std::string& what) {
        why = (pointer.empty() ? "/" : pointer) + " " + what;
        return false;
    }
    void newline(int depth) {
        out += '\n';
        out.append(size_t(depth), ' ');
    }
    static std::string escapePointer(const std::string& key) {
        std::string escaped;
        for (char c : key) escaped += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
        return escaped;
    }
    bool object(const Json& v, int depth, const std::string& pointer) {
        if (v.empty()) {
            out += "{}";
            return true;
        }
        out += '{';
        bool first = true;
        for (const auto& [key, item] : v.items()) {
            if (!first) out += ',';
            first = false;
            newline(depth + 1);
            if (!stringValue(Json(key), pointer)) return false;
            out += ": ";
            if (!value(item, depth + 1, pointer + "/" + escapePointer(key))) return false;
        }
        newline(depth);
        out += '}';
        return true;
    }
    bool array(const Json& v, int depth, const std::string& pointer) {
        if (v.empty()) {
            out += "[]";
            return true;
        }
        bool numbers = std::all_of(v.begin(), v.end(), [](const Json& item) {
            return isNumberText(item) || item.is_number();
        });
        out += '[';
        for (size_t i = 0; i < v.size(); ++i) {
            if (i > 0) out += numbers ? ", " : ",";
            if (!numbers) newline(depth + 1);
            if (!value(v[i], depth + 1, pointer + "/" + std::to_string(i))) return false;
        }
        if (!numbers) newline(depth);
        out += ']';
        return true;
    }
    bool numberTextValue(const Json& v, const std::string& pointer) {
        std::string_view text = numberText(v);
        double parsed = 0.0;
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
        // A number the file never held (floatNumber of a NaN) is not written; an overflowing
        // one it did hold ("1e999") is, as read.
        bool finite =
            ec == std::errc() ? std::isfinite(parsed) : ec == std::errc::result_out_of_range;
        if (!finite || end != text.data() + text.size())
            return fail(pointer, "is not a finite number");
        out += text;
        return true;
    }
    bool floatValue(double d, const std::string& pointer) {
        if (!std::isfinite(d)) return fail(pointer, "is not a finite number");
        out += pythonText(d);
        return true;
    }
    bool stringValue(const Json& v, const std::string& pointer) {
        try {
            out += v.dump(-1, ' ', false, Json::error_handler_t::strict);
        } catch (const Json::exception&) {
            return fail(pointer, "is not UTF-8 text");
        }
        return true;
    }
};

}  // namespace

// [SECTION] The interface
std::optional<Json> parse(std::string_view text, std::string& why, int maxDepth) {
    TextKeepingSax sax(maxDepth);
    bool ok =
        Json::sax_parse(text.begin(), text.end(), &sax, nlohmann::detail::input_format_t::json,
                        /*strict=*/true);
    if (!ok) {
        why = sax.why.empty() ? "not JSON" : sax.why;
        return std::nullopt;
    }
    return std::move(sax.root);
}

std::optional<std::string> write(const Json& document, std::string& why) {
    Writer writer;
    if (!writer.value(document, 0, "")) {
        why = writer.why;
        return std::nullopt;
    }
    return writer.out + '\n';
}

std::string floatText(float value) {
    return std::isfinite(value) ? pythonText(value) : "nan";
}

Json floatNumber(float value) {
    std::string text = floatText(value);
    return Json::binary(std::vector<std::uint8_t>(text.begin(), text.end()), kNumberText);
}

std::optional<double> numberValue(const Json& value) {
    if (value.is_number()) return value.get<double>();
    if (!isNumberText(value)) return std::nullopt;
    std::string_view text = numberText(value);
    double parsed = 0.0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return parsed;
}

bool isNumber(const Json& value) {
    return numberValue(value).has_value();
}

long long indexValue(const Json& value) {
    if (value.is_number_unsigned())
        return (long long)std::min<std::uint64_t>(value.get<std::uint64_t>(), LLONG_MAX);
    if (value.is_number_integer()) return std::max(value.get<long long>(), -1LL);
    return -1;
}

}  // namespace loom::gltfjson
