#pragma once
// A small JSON value with a strict parser (RFC 8259) and a stable, indented
// writer: enough for case.json and the importer's --json summary without a
// dependency. Objects keep their keys sorted, so output is reproducible.

#include "core/Result.h"

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace volfocus::io {

class Json {
public:
    using Array = std::vector<Json>;
    using Object = std::map<std::string, Json, std::less<>>;

    Json() = default;  // null
    Json(std::nullptr_t) {}
    Json(bool b) : value_(b) {}
    Json(int n) : value_(static_cast<double>(n)) {}
    Json(long n) : value_(static_cast<double>(n)) {}
    Json(long long n) : value_(static_cast<double>(n)) {}
    Json(unsigned n) : value_(static_cast<double>(n)) {}
    Json(unsigned long n) : value_(static_cast<double>(n)) {}
    Json(unsigned long long n) : value_(static_cast<double>(n)) {}
    Json(double d) : value_(d) {}
    Json(const char* s) : value_(std::string(s)) {}
    Json(std::string s) : value_(std::move(s)) {}
    Json(std::string_view s) : value_(std::string(s)) {}
    Json(Array a) : value_(std::move(a)) {}
    Json(Object o) : value_(std::move(o)) {}

    bool isNull() const { return std::holds_alternative<std::monostate>(value_); }
    bool isBool() const { return std::holds_alternative<bool>(value_); }
    bool isNumber() const { return std::holds_alternative<double>(value_); }
    bool isString() const { return std::holds_alternative<std::string>(value_); }
    bool isArray() const { return std::holds_alternative<Array>(value_); }
    bool isObject() const { return std::holds_alternative<Object>(value_); }

    bool asBool() const { return std::get<bool>(value_); }
    double asNumber() const { return std::get<double>(value_); }
    const std::string& asString() const { return std::get<std::string>(value_); }
    const Array& asArray() const { return std::get<Array>(value_); }
    Array& asArray() { return std::get<Array>(value_); }
    const Object& asObject() const { return std::get<Object>(value_); }
    Object& asObject() { return std::get<Object>(value_); }

    // Object member access; operator[] makes this value an object if null.
    Json& operator[](std::string_view key);
    // nullptr when this is not an object or has no such key.
    const Json* find(std::string_view key) const;

    // An array of numbers (vectors, matrix rows). Prefer it to an
    // initializer list of Json values, on which GCC 12 warns falsely.
    static Json numbers(std::initializer_list<double> values);

    // Two-space indentation, sorted keys, numbers as integers where exact.
    std::string dump() const;

private:
    void dumpTo(std::string& out, int indent) const;
    std::variant<std::monostate, bool, double, std::string, Array, Object> value_;
};

// `source` names the text in error messages ("case.json line 3, column 7").
Result<Json> parseJson(std::string_view text, std::string_view source);

}  // namespace volfocus::io
