#pragma once
// Errors as values at layer boundaries: a Result<T> holds either a T or an
// Error whose message is a full sentence that carries the offending values.

#include <string>
#include <utility>
#include <variant>

namespace volfocus {

struct Error {
    std::string message;
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return std::holds_alternative<T>(state_); }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<T>(state_); }
    const T& value() const& { return std::get<T>(state_); }
    T&& value() && { return std::get<T>(std::move(state_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<Error>(state_); }

private:
    std::variant<T, Error> state_;
};

// Result<void>: success or an Error.
template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error)), ok_(false) {}

    bool ok() const { return ok_; }
    explicit operator bool() const { return ok_; }
    const Error& error() const { return error_; }

private:
    Error error_;
    bool ok_ = true;
};

inline Result<void> success() { return {}; }

}  // namespace volfocus

// The forward of an error to the caller, in standard C++ (no statement
// expressions): in a function that returns a Result,
//
//     VOLFOCUS_TRY(auto text, readFile(path));  // text: the value; an Error returns
//     VOLFOCUS_TRY(writeFileAtomically(path, text));  // a Result<void>, or a value not needed
//
// A declaring form is a statement of the enclosing block, so it needs one of
// its own (not the body of an unbraced if). Neither the declaration nor the
// expression may have a comma outside parentheses.
#define VOLFOCUS_TRY(...) VOLFOCUS_TRY_PICK_(__VA_ARGS__, VOLFOCUS_TRY_DECLARE_, VOLFOCUS_TRY_CHECK_, )(__VA_ARGS__)

#define VOLFOCUS_TRY_PICK_(first, second, chosen, ...) chosen
#define VOLFOCUS_TRY_JOIN_(a, b) a##b
#define VOLFOCUS_TRY_NAME_(line) VOLFOCUS_TRY_JOIN_(volfocusTried_, line)
#define VOLFOCUS_TRY_DECLARE_(declaration, expression)                                                                 \
    auto VOLFOCUS_TRY_NAME_(__LINE__) = (expression);                                                                  \
    if (!VOLFOCUS_TRY_NAME_(__LINE__)) return VOLFOCUS_TRY_NAME_(__LINE__).error();                                    \
    declaration = std::move(VOLFOCUS_TRY_NAME_(__LINE__)).value()
#define VOLFOCUS_TRY_CHECK_(expression)                                                                                \
    do {                                                                                                               \
        if (auto volfocusTried_ = (expression); !volfocusTried_) return volfocusTried_.error();                        \
    } while (false)
