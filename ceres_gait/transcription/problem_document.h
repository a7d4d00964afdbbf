// Problem files in YAML or JSON, one schema: the text of a problem file
// becomes the JSON document that ParseProblemSpec validates
// (problem_spec.h), so that every key, check and message is the same for
// both.
//
// A YAML problem file holds the keys of the JSON format, with comments:
//
//   # The passive hopper of Fig. 3.
//   name: hopper_passive
//   model:
//     name: hopper1d
//     parameters: {zeta_l: 0.0}
//   time: {h: 0.1, duration: 6.0}
//   initial_state:
//     q: {y: 1.3, l: 1.0}
//
// Scalars follow YAML 1.2's core schema: null, ~ and an empty value are
// null; true and false are booleans; integers and decimals (1e-9, .5) are
// numbers; anything else, and every quoted scalar, is a string. Anchors
// and aliases are expanded; a key given twice is an error.
#ifndef CERES_GAIT_TRANSCRIPTION_PROBLEM_DOCUMENT_H_
#define CERES_GAIT_TRANSCRIPTION_PROBLEM_DOCUMENT_H_

#include <string>

#include "nlohmann/json.hpp"

namespace ceres_gait {

// True when `text` is read as JSON: its first character other than
// white space opens a JSON object or list. YAML otherwise.
bool LooksLikeJson(const std::string& text);

// Parses a problem file's text, JSON or YAML (LooksLikeJson), into
// *document. False with a one-line *error, "<source>: JSON: ..." or
// "<source>: YAML: line L, column C: ...", naming the key for a key given
// twice.
bool ParseProblemDocument(const std::string& text,
                          const std::string& source,
                          nlohmann::json* document,
                          std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_PROBLEM_DOCUMENT_H_
