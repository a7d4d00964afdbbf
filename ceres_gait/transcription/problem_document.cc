#include "ceres_gait/transcription/problem_document.h"

#include <cerrno>
#include <cstdlib>
#include <regex>

#include "yaml-cpp/yaml.h"

namespace ceres_gait {
namespace {

using nlohmann::json;

// A plain (unquoted) YAML scalar under the core schema.
json PlainScalar(const std::string& text) {
  static const std::regex null_pattern("~|null|Null|NULL|");
  static const std::regex true_pattern("true|True|TRUE");
  static const std::regex false_pattern("false|False|FALSE");
  static const std::regex integer_pattern("[-+]?[0-9]+");
  static const std::regex decimal_pattern(
      "[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  if (std::regex_match(text, null_pattern)) return nullptr;
  if (std::regex_match(text, true_pattern)) return true;
  if (std::regex_match(text, false_pattern)) return false;
  if (std::regex_match(text, integer_pattern)) {
    errno = 0;
    const long long value = std::strtoll(text.c_str(), nullptr, 10);
    if (errno == 0) return value;
  }
  if (std::regex_match(text, decimal_pattern)) {
    return std::strtod(text.c_str(), nullptr);
  }
  return text;
}

std::string Where(const YAML::Mark& mark) {
  return "line " + std::to_string(mark.line + 1) + ", column " +
         std::to_string(mark.column + 1);
}

// Converts `node` (at `path`, for messages) into *value.
bool ToJson(const YAML::Node& node,
            const std::string& path,
            json* value,
            std::string* error) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      *value = nullptr;
      return true;
    case YAML::NodeType::Scalar:
      // yaml-cpp tags a quoted scalar "!" and a plain one "?".
      *value =
          node.Tag() == "!" ? json(node.Scalar()) : PlainScalar(node.Scalar());
      return true;
    case YAML::NodeType::Sequence:
      *value = json::array();
      for (size_t i = 0; i < node.size(); ++i) {
        json item;
        if (!ToJson(
                node[i], path + "[" + std::to_string(i) + "]", &item, error)) {
          return false;
        }
        value->push_back(item);
      }
      return true;
    case YAML::NodeType::Map:
      *value = json::object();
      for (const auto& entry : node) {
        if (!entry.first.IsScalar()) {
          *error = Where(entry.first.Mark()) + ": " +
                   (path.empty() ? "a key" : path + ": a key") +
                   " must be a name";
          return false;
        }
        const std::string key = entry.first.Scalar();
        const std::string field = path.empty() ? key : path + "." + key;
        if (value->contains(key)) {
          *error = Where(entry.first.Mark()) + ": " + field + ": given twice";
          return false;
        }
        if (!ToJson(entry.second, field, &(*value)[key], error)) return false;
      }
      return true;
  }
  *error = Where(node.Mark()) + ": " + path + ": not a YAML value";
  return false;
}

bool ParseYaml(const std::string& text,
               const std::string& source,
               json* document,
               std::string* error) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& exception) {
    *error = source + ": YAML: " + Where(exception.mark) + ": " + exception.msg;
    return false;
  }
  std::string why;
  if (!ToJson(root, "", document, &why)) {
    *error = source + ": YAML: " + why;
    return false;
  }
  return true;
}

}  // namespace

bool LooksLikeJson(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos &&
         (text[first] == '{' || text[first] == '[');
}

bool ParseProblemDocument(const std::string& text,
                          const std::string& source,
                          json* document,
                          std::string* error) {
  if (!LooksLikeJson(text)) return ParseYaml(text, source, document, error);
  try {
    *document = json::parse(text);
  } catch (const json::exception& parse_error) {
    *error = source + ": JSON: " + parse_error.what();
    return false;
  }
  return true;
}

}  // namespace ceres_gait
