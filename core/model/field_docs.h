// Every scenario field with its kind, unit, default, allowed range and a one-line
// description, walked from the structs' own field lists (visit_fields), so the list cannot
// miss a field: `reinit defaults --describe` prints it and docs/config.md holds it.
#pragma once

#include <string>
#include <vector>

namespace reinit {

struct FieldDoc {
  std::string path;         // e.g. "model.joints.k_r"; list elements as "pushes[].force"
  std::string unit;         // "" for non-numeric fields, "1" for dimensionless numbers
  std::string default_text;
  std::string range_text;   // "[0, 1e+09]", "one of: square, half_sine", "true or false", ...
  std::string description;  // "" when the table in field_docs.cpp lacks the field
};

std::vector<FieldDoc> scenario_fields();

// the one-line description of a field path ("" when there is none)
std::string field_description(const std::string& path);
// every path the table of one-line descriptions names (a test checks each is a field)
std::vector<std::string> described_field_paths();

// scenario_fields() as a Markdown table (what docs/config.md holds)
std::string fields_markdown();

}  // namespace reinit
