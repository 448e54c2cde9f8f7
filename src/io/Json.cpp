#include "io/Json.h"

#include "core/Format.h"
#include "core/ParseNumber.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace volfocus::io {

Json& Json::operator[](std::string_view key) {
    if (isNull()) value_ = Object{};
    Object& object = asObject();
    auto it = object.find(key);
    if (it == object.end()) it = object.emplace(std::string(key), Json()).first;
    return it->second;
}

Json Json::numbers(std::initializer_list<double> values) {
    Array array;
    array.reserve(values.size());
    for (const double v : values) array.emplace_back(v);
    return Json(std::move(array));
}

const Json* Json::find(std::string_view key) const {
    if (!isObject()) return nullptr;
    const Object& object = asObject();
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &it->second;
}

namespace {

void dumpString(std::string& out, const std::string& s) {
    out += '"';
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += ch;
            }
        }
    }
    out += '"';
}

void dumpNumber(std::string& out, double d) {
    if (!std::isfinite(d)) {
        out += "null";  // JSON has no NaN or infinity
        return;
    }
    if (d == 0.0) d = 0.0;  // no "-0"
    char buf[32];
    if (d == std::trunc(d) && std::abs(d) < 9.007199254740992e15) {
        std::snprintf(buf, sizeof buf, "%.0f", d);
    } else {
        // Shortest text that reads back to the same double.
        const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, d);
        out.append(buf, ec == std::errc() ? end : buf);
        return;
    }
    out += buf;
}

}  // namespace

void Json::dumpTo(std::string& out, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    const std::string closePad(static_cast<std::size_t>(indent), ' ');
    if (isNull()) {
        out += "null";
    } else if (isBool()) {
        out += asBool() ? "true" : "false";
    } else if (isNumber()) {
        dumpNumber(out, asNumber());
    } else if (isString()) {
        dumpString(out, asString());
    } else if (isArray()) {
        const Array& a = asArray();
        // Arrays of numbers stay on one line: vectors and matrix rows.
        bool flat = true;
        for (const Json& v : a) flat = flat && (v.isNumber() || v.isBool() || v.isNull());
        if (a.empty()) {
            out += "[]";
        } else if (flat) {
            out += '[';
            for (std::size_t i = 0; i < a.size(); ++i) {
                if (i) out += ", ";
                a[i].dumpTo(out, indent);
            }
            out += ']';
        } else {
            out += "[\n";
            for (std::size_t i = 0; i < a.size(); ++i) {
                out += pad;
                a[i].dumpTo(out, indent + 2);
                out += i + 1 < a.size() ? ",\n" : "\n";
            }
            out += closePad + ']';
        }
    } else {
        const Object& o = asObject();
        if (o.empty()) {
            out += "{}";
            return;
        }
        out += "{\n";
        std::size_t i = 0;
        for (const auto& [key, value] : o) {
            out += pad;
            dumpString(out, key);
            out += ": ";
            value.dumpTo(out, indent + 2);
            out += ++i < o.size() ? ",\n" : "\n";
        }
        out += closePad + '}';
    }
}

std::string Json::dump() const {
    std::string out;
    dumpTo(out, 0);
    out += '\n';
    return out;
}

// GCC 12 reports the inactive members of the std::variant inside a moved
// Result<Json> as "maybe uninitialized" (a known false positive of its
// variant move); the parser moves such results everywhere.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace {

class Parser {
public:
    Parser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

    Result<Json> parseDocument() {
        skipSpace();
        auto value = parseValue(0);
        if (!value) return value;
        skipSpace();
        if (pos_ != text_.size()) return fail("unexpected text after the JSON value");
        return value;
    }

private:
    static constexpr int kMaxDepth = 64;

    Error fail(std::string_view what) const {
        int line = 1;
        int column = 1;
        for (std::size_t i = 0; i < pos_ && i < text_.size(); ++i) {
            if (text_[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        return Error{format("{} is not valid JSON: {} at line {}, column {}.", source_, what, line, column)};
    }

    void skipSpace() {
        while (pos_ < text_.size() &&
               (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
            ++pos_;
    }

    bool consume(std::string_view word) {
        if (text_.substr(pos_, word.size()) != word) return false;
        pos_ += word.size();
        return true;
    }

    Result<Json> parseValue(int depth) {
        if (depth > kMaxDepth) return fail("nesting deeper than 64 levels");
        if (pos_ >= text_.size()) return fail("the text ends where a value should be");
        const char c = text_[pos_];
        if (c == '{') return parseObject(depth);
        if (c == '[') return parseArray(depth);
        if (c == '"') {
            VOLFOCUS_TRY(auto s, parseString());
            return Json(std::move(s));
        }
        if (consume("true")) return Json(true);
        if (consume("false")) return Json(false);
        if (consume("null")) return Json();
        if (c == '-' || (c >= '0' && c <= '9')) return parseNumber();
        return fail(format("unexpected character '{}'", c));
    }

    Result<Json> parseNumber() {
        const std::size_t start = pos_;
        if (text_[pos_] == '-') ++pos_;
        const auto digits = [&] {
            const std::size_t from = pos_;
            while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
            return pos_ - from;
        };
        if (pos_ < text_.size() && text_[pos_] == '0') {
            ++pos_;
        } else if (digits() == 0) {
            return fail("a number without digits");
        }
        if (pos_ < text_.size() && text_[pos_] == '.') {
            ++pos_;
            if (digits() == 0) return fail("a number without digits after the point");
        }
        if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
            ++pos_;
            if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
            if (digits() == 0) return fail("a number without exponent digits");
        }
        // The grammar is JSON's, checked above; parseNumber refuses only what
        // a double cannot hold.
        const Result<double> d = volfocus::parseNumber(text_.substr(start, pos_ - start));
        if (!d) {
            pos_ = start;
            return fail("a number out of range");
        }
        return Json(*d);
    }

    static void appendUtf8(std::string& out, std::uint32_t cp) {
        if (cp < 0x80) {
            out += static_cast<char>(cp);
        } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (cp >> 18));
            out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    bool hex4(std::uint32_t& cp) {
        if (pos_ + 4 > text_.size()) return false;
        cp = 0;
        for (int i = 0; i < 4; ++i) {
            const char h = text_[pos_++];
            cp <<= 4;
            if (h >= '0' && h <= '9') cp |= static_cast<std::uint32_t>(h - '0');
            else if (h >= 'a' && h <= 'f') cp |= static_cast<std::uint32_t>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F') cp |= static_cast<std::uint32_t>(h - 'A' + 10);
            else return false;
        }
        return true;
    }

    Result<std::string> parseString() {
        ++pos_;  // opening quote
        std::string out;
        while (true) {
            if (pos_ >= text_.size()) return fail("a string without its closing quote");
            const char c = text_[pos_++];
            if (c == '"') return out;
            if (static_cast<unsigned char>(c) < 0x20) return fail("a control character inside a string");
            if (c != '\\') {
                out += c;
                continue;
            }
            if (pos_ >= text_.size()) return fail("a string without its closing quote");
            const char e = text_[pos_++];
            switch (e) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                std::uint32_t cp = 0;
                if (!hex4(cp)) return fail("a \\u escape without four hex digits");
                if (cp >= 0xD800 && cp < 0xDC00) {
                    std::uint32_t low = 0;
                    if (!consume("\\u") || !hex4(low) || low < 0xDC00 || low >= 0xE000)
                        return fail("an unpaired UTF-16 surrogate");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                }
                appendUtf8(out, cp);
                break;
            }
            default: return fail(format("an unknown escape '\\{}'", e));
            }
        }
    }

    Result<Json> parseArray(int depth) {
        ++pos_;
        Json::Array array;
        skipSpace();
        if (consume("]")) return Json(std::move(array));
        while (true) {
            skipSpace();
            auto value = parseValue(depth + 1);
            if (!value) return value;
            array.push_back(std::move(value).value());
            skipSpace();
            if (consume("]")) return Json(std::move(array));
            if (!consume(",")) return fail("expected ',' or ']' in an array");
        }
    }

    Result<Json> parseObject(int depth) {
        ++pos_;
        Json::Object object;
        skipSpace();
        if (consume("}")) return Json(std::move(object));
        while (true) {
            skipSpace();
            if (pos_ >= text_.size() || text_[pos_] != '"') return fail("expected a quoted key in an object");
            VOLFOCUS_TRY(auto key, parseString());
            skipSpace();
            if (!consume(":")) return fail("expected ':' after a key");
            skipSpace();
            auto value = parseValue(depth + 1);
            if (!value) return value;
            if (!object.emplace(key, std::move(value).value()).second)
                return fail(format("the key '{}' appears twice", key));
            skipSpace();
            if (consume("}")) return Json(std::move(object));
            if (!consume(",")) return fail("expected ',' or '}' in an object");
        }
    }

    std::string_view text_;
    std::string_view source_;
    std::size_t pos_ = 0;
};

}  // namespace

Result<Json> parseJson(std::string_view text, std::string_view source) { return Parser(text, source).parseDocument(); }

#pragma GCC diagnostic pop

}  // namespace volfocus::io
