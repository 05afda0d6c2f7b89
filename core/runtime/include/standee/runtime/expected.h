// Value-or-error results for everything that can fail because of user data.
// Programmer misuse is an assertion (STANDEE_ASSERT); bad files, bad JSON and the like are an Error
// returned by value. No exception crosses the public API of core/.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace standee {

/// What went wrong with user data, worded for the person who owns the file.
/// message() reads "FILE: WHERE: WHAT", the form the command-line contract promises.
struct Error {
  std::string file;   ///< File the problem is in (as the user named it), may be empty.
  std::string where;  ///< Location inside the file: a JSON pointer, "pixel 12,40", a view name...
  std::string what;   ///< The problem, one sentence, no trailing period.

  [[nodiscard]] std::string message() const;
  bool operator==(const Error&) const = default;
};

/// A non-fatal remark about user data (an unknown JSON field, say). Same shape as Error.
using Warning = Error;

/// Every problem found in one file: errors make it unusable, warnings do not.
struct Diagnostics {
  std::vector<Error> errors;
  std::vector<Warning> warnings;
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

/// Either a T or an Error. Access to the wrong alternative is a programmer error and aborts.
template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(checked(true)); }
  const T& value() const& { return std::get<0>(checked(true)); }
  T&& value() && { return std::get<0>(std::move(checked(true))); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(checked(false)); }

 private:
  const std::variant<T, Error>& checked(bool wantValue) const {
    if (ok() != wantValue) {
      std::fprintf(stderr, "standee::Expected: accessed the %s of a result that holds %s\n",
                   wantValue ? "value" : "error", ok() ? "a value" : "an error");
      std::abort();
    }
    return state_;
  }
  std::variant<T, Error>& checked(bool wantValue) {
    std::as_const(*this).checked(wantValue);
    return state_;
  }
  std::variant<T, Error> state_;
};

/// Result of an operation that yields nothing but may fail.
struct Done {
  bool operator==(const Done&) const = default;
};
using Status = Expected<Done>;

}  // namespace standee

/// Programmer-error check that stays on in release builds. Message starts with the function name.
#define STANDEE_ASSERT(condition, message)                               \
  do {                                                                   \
    if (!(condition)) {                                                  \
      std::fprintf(stderr, "%s (%s:%d)\n", message, __FILE__, __LINE__); \
      std::abort();                                                      \
    }                                                                    \
  } while (false)
