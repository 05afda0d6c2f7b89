// The viewer's file readers (scene, camera path) on the one JSON reader (runtime/detail/
// json_reader.h): reports read "FILE: /json/pointer: what".
#pragma once

#include <cmath>
#include <cstdio>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/limits.h"

namespace standee::render::json_reading {

using Json = nlohmann::json;

/// Parses `text` (bounded size and nesting). Errors name the file and, for syntax, the line.
inline Expected<Json> parse(const std::string& text, const std::string& file) {
  return json_reader::parse<Json>(text, file);
}

/// Reads fields of one JSON object through the one JSON reader, adding the viewer's vectors and
/// colours; the first problem is kept in `problem` (a file's entry is left out for it).
class FieldReader {
 public:
  FieldReader(std::string file, std::string pointer, const Json& object)
      : pointer_(std::move(pointer)), object_(object), reader_(std::move(file)) {}

  std::optional<Error> problem;

  void fail(const std::string& key, const std::string& what) {
    reader_.error(key.empty() ? pointer_ : json_reader::child(pointer_, key), what);
    keepFirst();
  }
  const Json* find(const std::string& key) { return reader_.find(object_, pointer_, key, false); }
  std::optional<double> number(const std::string& key, double lowest, double highest) {
    return kept(reader_.optionalNumber(object_, pointer_, key, false, lowest, highest));
  }
  /// An array of `minCount`..3 numbers within ±limit (missing trailing ones stay as in `fallback`).
  std::optional<glm::vec3> vector(const std::string& key, std::size_t minCount, double limit, glm::vec3 fallback) {
    const Json* value = find(key);
    if (!value) return std::nullopt;
    if (!value->is_array() || value->size() < minCount || value->size() > 3) {
      fail(key, "expected an array of " + std::to_string(minCount) + (minCount == 3 ? "" : " or 3") + " numbers");
      return std::nullopt;
    }
    glm::vec3 v = fallback;
    const std::string path = json_reader::child(pointer_, key);
    for (std::size_t i = 0; i < value->size(); ++i) {
      const auto n = reader_.numberValue((*value)[i], json_reader::child(path, i), -limit, limit);
      if (!kept(n)) return std::nullopt;
      v[static_cast<int>(i)] = static_cast<float>(*n);
    }
    return v;
  }
  std::optional<glm::vec3> colour(const std::string& key) {
    auto c = vector(key, 3, 1.0e9, glm::vec3(0.0f));
    if (c && (glm::any(glm::lessThan(*c, glm::vec3(0.0f))) || glm::any(glm::greaterThan(*c, glm::vec3(1.0f))))) {
      fail(key, "colour components must be from 0 to 1");
      return std::nullopt;
    }
    return c;
  }
  std::optional<std::string> string(const std::string& key) {
    return kept(reader_.optionalString(object_, pointer_, key, false));
  }
  /// Problems for keys not in `known` (typos should not pass silently).
  void rejectUnknown(std::initializer_list<std::string_view> known) {
    reader_.checkKeys(object_, pointer_, known, true);
    keepFirst();
  }

 private:
  void keepFirst() {
    if (!problem && !reader_.diagnostics.errors.empty()) problem = reader_.diagnostics.errors.front();
  }
  template <class T>
  std::optional<T> kept(std::optional<T> value) {
    keepFirst();
    return value;
  }

  std::string pointer_;
  const Json& object_;
  json_reader::Reader<Json> reader_;
};

/// Checks {"format": {"name": NAME, "version": <= VERSION}}.
inline Status checkFormat(const Json& root, const std::string& file, const std::string& name, int version) {
  json_reader::Reader<Json> reader(file);
  if (!reader.formatVersion(root, name, version)) return reader.diagnostics.errors.front();
  return Done{};
}

}  // namespace standee::render::json_reading
