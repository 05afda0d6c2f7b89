// The one way Standee reads JSON that may be hostile: bounded parsing, and field reads that name
// the file, the JSON pointer and the problem. Every reader of our JSON formats uses it: the
// project (project_json.cpp), the build index and recovery files (the tolerant reads at the end),
// the viewer's scene and camera-path files.
//
// nlohmann's value(key, default) throws when the field has another type and converts an
// out-of-range number to int with undefined behaviour (both found by fuzzing); nothing here
// throws or converts out of range.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/limits.h"

namespace standee::json_reader {

/// The deepest nesting of arrays and objects in `text` (strings skipped); a linear scan done
/// before parsing, so a hostile file cannot exhaust the stack.
int nestingDepth(std::string_view text);

/// RFC 6901 JSON pointer of `key` / `index` under `path`.
std::string child(const std::string& path, std::string_view key);
std::string child(const std::string& path, std::size_t index);

/// "a number", "an object", ... for messages.
template <class Json>
const char* typeName(const Json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  return "an object";
}

/// Parses `text` of at most `maxBytes` (a recovery file holds masks: it has its own limit) within
/// limits::kMaxJsonDepth. Errors name `file` and, for a syntax error, its line and column.
template <class Json>
Expected<Json> parse(std::string_view text, const std::string& file,
                     std::uint64_t maxBytes = limits::kMaxJsonFileBytes) {
  if (text.size() > maxBytes) {
    return Error{file, "/", "JSON text is over the limit of " + std::to_string(maxBytes) + " bytes"};
  }
  if (nestingDepth(text) > limits::kMaxJsonDepth) {
    return Error{file, "/", "JSON nesting is deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels"};
  }
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const typename Json::parse_error& e) {
    // e.byte is the 1-based offset of the problem.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      column = text[i] == '\n' ? 1 : column + 1;
      line += text[i] == '\n';
    }
    const std::string what = e.what();
    const auto at = what.find("syntax error");
    return Error{file, "line " + std::to_string(line) + ", column " + std::to_string(column),
                 "malformed JSON: " + (at == std::string::npos ? what : what.substr(at))};
  } catch (const typename Json::exception& e) {
    // Not a syntax error: a number too large for a double (1e999) is refused with out_of_range.
    return Error{file, "/", std::string("malformed JSON: ") + e.what()};
  }
}

/// An integer value within [lo, hi]; nullopt for another type, a fraction or out of range.
template <class Json>
std::optional<long long> integerIn(const Json& value, long long lo, long long hi) {
  if (!value.is_number_integer()) return std::nullopt;
  if (value.is_number_unsigned() &&
      value.template get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
    return std::nullopt;
  const auto x = value.template get<long long>();
  if (x < lo || x > hi) return std::nullopt;
  return x;
}

/// Walks a document and collects every problem (errors and warnings), each at its JSON pointer;
/// every read reports its own problem and returns the fallback (or nullopt).
template <class Json>
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  Diagnostics diagnostics;
  [[nodiscard]] const std::string& file() const { return file_; }

  void error(const std::string& path, std::string what) {
    diagnostics.errors.push_back({file_, shown(path), std::move(what)});
  }
  void warning(const std::string& path, std::string what) {
    diagnostics.warnings.push_back({file_, shown(path), std::move(what)});
  }

  /// Keys of `object` not in `known`: warnings ("ignored"), or errors when `strict`.
  void checkKeys(const Json& object, const std::string& path, std::initializer_list<std::string_view> known,
                 bool strict = false) {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool isKnown = false;
      for (std::string_view key : known) isKnown = isKnown || key == it.key();
      if (isKnown) continue;
      if (strict) {
        error(child(path, it.key()), "unknown field");
      } else {
        warning(child(path, it.key()), "unknown field, ignored");
      }
    }
  }

  /// The field, or null (reported as missing when `required`).
  const Json* find(const Json& parent, const std::string& path, std::string_view key, bool required) {
    if (!parent.is_object()) return nullptr;
    auto it = parent.find(std::string(key));
    if (it == parent.end()) {
      if (required) error(child(path, key), "missing required field");
      return nullptr;
    }
    return &*it;
  }

  const Json* object(const Json& parent, const std::string& path, std::string_view key, bool required) {
    const Json* value = find(parent, path, key, required);
    if (value && !value->is_object()) {
      error(child(path, key), std::string("expected an object, found ") + typeName(*value));
      return nullptr;
    }
    return value;
  }

  const Json* array(const Json& parent, const std::string& path, std::string_view key, bool required) {
    const Json* value = find(parent, path, key, required);
    if (value && !value->is_array()) {
      error(child(path, key), std::string("expected an array, found ") + typeName(*value));
      return nullptr;
    }
    return value;
  }

  /// A string of at most limits::kMaxStringBytes without control characters.
  std::optional<std::string> optionalString(const Json& parent, const std::string& path, std::string_view key,
                                            bool required) {
    const Json* value = find(parent, path, key, required);
    if (!value) return std::nullopt;
    if (!value->is_string()) {
      error(child(path, key), std::string("expected a string, found ") + typeName(*value));
      return std::nullopt;
    }
    auto text = value->template get<std::string>();
    if (text.size() > limits::kMaxStringBytes) {
      error(child(path, key), "string is longer than " + std::to_string(limits::kMaxStringBytes) + " bytes");
      return std::nullopt;
    }
    for (unsigned char c : text) {
      if (c < 0x20) {
        error(child(path, key), "string contains a control character");
        return std::nullopt;
      }
    }
    return text;
  }
  std::string string(const Json& parent, const std::string& path, std::string_view key, bool required) {
    return optionalString(parent, path, key, required).value_or(std::string());
  }

  /// A finite number in [lo, hi] (or (lo, hi] when loOpen).
  std::optional<double> optionalNumber(const Json& parent, const std::string& path, std::string_view key, bool required,
                                       double lo, double hi, bool loOpen = false) {
    const Json* value = find(parent, path, key, required);
    if (!value) return std::nullopt;
    return numberValue(*value, child(path, key), lo, hi, loOpen);
  }
  double number(const Json& parent, const std::string& path, std::string_view key, bool required, double fallback,
                double lo, double hi, bool loOpen = false) {
    return optionalNumber(parent, path, key, required, lo, hi, loOpen).value_or(fallback);
  }
  double checkNumber(const Json& value, const std::string& path, double fallback, double lo, double hi,
                     bool loOpen = false) {
    return numberValue(value, path, lo, hi, loOpen).value_or(fallback);
  }
  std::optional<double> numberValue(const Json& value, const std::string& path, double lo, double hi,
                                    bool loOpen = false) {
    if (!value.is_number()) {
      error(path, std::string("expected a number, found ") + typeName(value));
      return std::nullopt;
    }
    const auto x = value.template get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (loOpen && x == lo)) {
      error(path, "value " + value.dump() + " is outside " + (loOpen ? "(" : "[") + shownNumber(lo) + ", " +
                      shownNumber(hi) + "]");
      return std::nullopt;
    }
    return x;
  }

  long long integer(const Json& parent, const std::string& path, std::string_view key, bool required,
                    long long fallback, long long lo, long long hi) {
    const Json* value = find(parent, path, key, required);
    if (!value) return fallback;
    if (!value->is_number_integer()) {
      error(child(path, key), std::string("expected an integer, found ") +
                                  (value->is_number() ? "a fractional number" : typeName(*value)));
      return fallback;
    }
    if (const auto x = integerIn(*value, lo, hi)) return *x;
    error(child(path, key),
          "value " + value->dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return fallback;
  }

  bool boolean(const Json& parent, const std::string& path, std::string_view key, bool fallback) {
    const Json* value = find(parent, path, key, false);
    if (!value) return fallback;
    if (!value->is_boolean()) {
      error(child(path, key), std::string("expected true or false, found ") + typeName(*value));
      return fallback;
    }
    return value->template get<bool>();
  }

  /// {"format": {"name": NAME, "version": N}} with N from 1 to 1,000,000 and at most `newest`: N,
  /// or nullopt after an error (a newer version says so: the file is left as it is).
  std::optional<long long> formatVersion(const Json& root, std::string_view name, long long newest) {
    if (!root.is_object()) {
      error("", std::string("expected a JSON object at the top, found ") + typeName(root));
      return std::nullopt;
    }
    const std::size_t before = diagnostics.errors.size();
    const Json* format = object(root, "", "format", true);
    if (!format) return std::nullopt;
    checkKeys(*format, "/format", {"name", "version"});
    const auto found = optionalString(*format, "/format", "name", true);
    if (found && *found != name) {
      error("/format/name", "this is a '" + *found + "' file, not a " + std::string(name) + " file");
    }
    const long long version = integer(*format, "/format", "version", true, 0, 1, 1000000);
    if (diagnostics.errors.size() != before) return std::nullopt;
    if (version > newest) {
      error("/format/version", "written by a newer Standee (format version " + std::to_string(version) +
                                   "; this build reads up to " + std::to_string(newest) +
                                   "); update Standee to open it. The file was not changed");
      return std::nullopt;
    }
    return version;
  }

 private:
  static std::string shown(const std::string& path) { return path.empty() ? std::string("/") : path; }
  static std::string shownNumber(double x) { return Json(x).dump(); }

  std::string file_;
};

// Tolerant reads, for files Standee wrote itself (the build index, recovery files): any
// problem means "not usable", so they return the fallback instead of reporting.

/// The string at `key` of `object`, or `fallback` when `object` is not an object or the field is
/// missing or not a string.
template <class Json>
std::string stringOr(const Json& object, const char* key, const std::string& fallback = {}) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->template get<std::string>() : fallback;
}

/// The integer at `key` of `object` within [lo, hi]; nullopt otherwise (missing, another type, a
/// fraction, out of range).
template <class Json>
std::optional<std::int64_t> integerAt(const Json& object, const char* key, std::int64_t lo = INT32_MIN,
                                      std::int64_t hi = INT32_MAX) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end()) return std::nullopt;
  const auto x = integerIn(*it, lo, hi);
  return x ? std::optional<std::int64_t>(*x) : std::nullopt;
}

}  // namespace standee::json_reader
