#pragma once
// The "numerics" block of the job document as one table: each field's JSON name, type, range,
// unit and doc, and its place in core::NumericsSpec, written once. The parser (parse_job), the
// echoed effective parameters and the OpenAPI schema of the block are loops over these rows;
// the defaults are not in the table but in the presets (core::NumericsSpec's in-class defaults
// are the "paper" preset, preset_numerics() the others).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/api/job.hpp"
#include "slosh/core/params.hpp"

namespace slosh::api {

/// The JSON type of a numerics field.
enum class FieldType {
  kNumber,   // a finite number within the row's range
  kInteger,  // an integral number within the row's range (60 and 60.0 alike)
  kBoolean,  // true or false
  kChoice,   // one of the row's choices, a string
};

/// The accepted interval of a kNumber or kInteger field: min < v (min <= v when min is
/// inclusive) and v < max (v <= max when max is inclusive).
struct FieldRange {
  double min = 0.0;
  double max = 0.0;
  bool min_exclusive = false;
  bool max_exclusive = false;
  bool contains(double v) const {
    return (min_exclusive ? v > min : v >= min) && (max_exclusive ? v < max : v <= max);
  }
};

/// One field of the "numerics" block. A field with get and set reads and writes a
/// core::NumericsSpec member (their JSON value: a number, a bool or a choice's name); one
/// without is a selector that parse_job() reads before the others (the preset, and the
/// "resolution": "auto" request with its tolerance), with its default in selector_default.
struct NumericsField {
  const char* name = "";   // the key in "numerics"
  FieldType type = FieldType::kNumber;
  FieldRange range;                  // kNumber, kInteger
  std::vector<std::string> choices;  // kChoice: the accepted strings
  const char* alternative = nullptr;  // kNumber: a string accepted instead of a number
                                      // ("auto" for dt), or none
  const char* unit = "";   // SI unit of the value, "" for a pure number
  const char* doc = "";    // one or two sentences for the schema's description
  nlohmann::json (*get)(const core::NumericsSpec&) = nullptr;
  // Precondition: value has passed validate_numerics_value() for this row.
  void (*set)(core::NumericsSpec&, const nlohmann::json& value) = nullptr;
  // What the effective parameters echo when it is not get() of the job's numerics (particles_y:
  // the count derived from the spacing when it was 0); nullptr echoes get().
  nlohmann::json (*echo)(const core::SimParams&) = nullptr;
  nlohmann::json selector_default;  // a selector's default; null for none

  bool is_selector() const { return get == nullptr; }
};

/// Every field of the "numerics" block, in the order the parser reads them and the schema lists
/// them: the selectors first. No other key is accepted.
const std::vector<NumericsField>& numerics_fields();

/// The row of a key, or nullptr when the block has no such field.
const NumericsField* find_numerics_field(const std::string& name);

/// Checks one present (non-null) value against its row and returns it normalised (an integer
/// field's 60.0 as 60). Throws ValidationError at path ("numerics.beta") naming the reason: the
/// wrong type, the range ("must be in [1, 6], got 7") or the choices.
nlohmann::json validate_numerics_value(const NumericsField& field, const nlohmann::json& value,
                                       const std::string& path);

/// The value of every non-selector field, by name, as the effective parameters echo it.
nlohmann::json effective_numerics(const core::SimParams& params);

/// The OpenAPI 3.0 schema of the "numerics" block made from the rows: every field with its type,
/// range (minimum, maximum, exclusiveMinimum, exclusiveMaximum), enum, default (the "paper"
/// preset's, with "x-preset-defaults" listing each preset's value where they differ) and
/// description; additionalProperties false. Keys in table order.
nlohmann::ordered_json numerics_schema();

/// The lines of api/openapi.yaml between kSchemaBegin and kSchemaEnd hold numerics_schema() as
/// JSON (a YAML 1.2 flow mapping), each line indented like the begin marker.
inline constexpr const char* kSchemaBegin = "# numerics schema: generated from the table";
inline constexpr const char* kSchemaEnd = "# end of the generated numerics schema";

/// The OpenAPI document text with the generated block replaced by numerics_schema(); throws
/// std::runtime_error when the markers are missing or out of order.
std::string with_numerics_schema(const std::string& openapi_yaml);

}  // namespace slosh::api
