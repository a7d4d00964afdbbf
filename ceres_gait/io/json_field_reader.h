// Typed reading of the fields of a JSON document for the study files'
// readers (sweep.json, atlas.json): JsonFieldReader gets object[key] as a
// double, int, bool or string and, when it is missing or of another type,
// fails with one line naming the file and the field's path
// ("sweep.json: points[3].speed: must be a number"); the first failure's
// message is kept. ReadJsonDocument opens, parses and checks the format
// version of such a file.
#ifndef CERES_GAIT_IO_JSON_FIELD_READER_H_
#define CERES_GAIT_IO_JSON_FIELD_READER_H_

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include "ceres_gait/io/provenance.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace json_field_reader_internal {

using nlohmann::json;

// The JSON type check and the error text of each field type.
inline bool IsA(const json& value, const double*) { return value.is_number(); }
inline bool IsA(const json& value, const int*) {
  return value.is_number_integer();
}
inline bool IsA(const json& value, const bool*) { return value.is_boolean(); }
inline bool IsA(const json& value, const std::string*) {
  return value.is_string();
}
inline const char* Expected(const double*) { return "must be a number"; }
inline const char* Expected(const int*) { return "must be an integer"; }
inline const char* Expected(const bool*) { return "must be true or false"; }
inline const char* Expected(const std::string*) { return "must be a string"; }

}  // namespace json_field_reader_internal

// Typed access with the path of the field in the error.
class JsonFieldReader {
 public:
  JsonFieldReader(std::string source, std::string* error)
      : source_(std::move(source)), error_(error) {}

  // object[key] as a T (double, int, bool or std::string); false with the
  // field's path in the error when it is missing or of another type.
  template <typename T>
  bool Get(const nlohmann::json& object,
           const char* key,
           const std::string& where,
           T* value) {
    if (!Has(object, key, where) ||
        !json_field_reader_internal::IsA(object[key], value)) {
      return Fail(where + key, json_field_reader_internal::Expected(value));
    }
    *value = object[key].get<T>();
    return true;
  }
  // A number, or null for an undefined value (HUGE_VAL).
  bool GetOrNull(const nlohmann::json& object,
                 const char* key,
                 const std::string& where,
                 double* value) {
    if (Has(object, key, where) && object[key].is_null()) {
      *value = HUGE_VAL;
      return true;
    }
    return Get(object, key, where, value);
  }
  bool Fail(const std::string& field, const std::string& what) {
    if (error_->empty()) *error_ = source_ + ": " + field + ": " + what;
    return false;
  }

 private:
  bool Has(const nlohmann::json& object,
           const char* key,
           const std::string& where) {
    return object.is_object() && object.contains(key)
               ? true
               : Fail(where + key, "missing");
  }

  std::string source_;
  std::string* error_;
};

// The document in the file at `path`; false with "<path>: cannot open",
// "<path>: JSON: ..." or CheckFormatVersion's message.
inline bool ReadJsonDocument(const std::string& path,
                             nlohmann::json* document,
                             std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = path + ": cannot open";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  try {
    *document = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& parse_error) {
    *error = path + ": JSON: " + parse_error.what();
    return false;
  }
  return CheckFormatVersion(*document, path, error);
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_IO_JSON_FIELD_READER_H_
