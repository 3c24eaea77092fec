// A numeric scenario field named by path ("pushes[0].force", "phi_c_schedule.values[1]",
// "model.neural.weights[3].w"), found through the structs' field lists (visit_fields): a sweep
// axis sets its cells' field on the Scenario itself, with no JSON in between.
#pragma once

#include <string>
#include <vector>

#include "core/model/scenario.h"

namespace reinit {

struct FieldPath {
  struct Token {
    std::string key;  // object key, or empty for an index
    size_t index = 0;
  };
  std::vector<Token> tokens;
  std::string text;  // canonical form, e.g. "pushes[0].force"

  // phi_c_schedule.values[k]: set past its end, the list grows with phi_c_normal entries
  // (unscheduled steps use phi_c_normal anyway)
  bool is_schedule() const;
};

// ConfigError at `where` for a malformed path or an index above 10000
FieldPath parse_field_path(const std::string& path, const std::string& where);

struct FieldInfo {
  bool numeric = false;  // the path names a number (a real, an integer or a list entry)
  std::string unit;      // its unit ("1" for integers)
};

// what the path names in sc, without changing sc
FieldInfo find_field(const Scenario& sc, const FieldPath& p);

// set the numeric field to value (an integer field takes it as a whole number). With
// Check::as_reader, first a ConfigError at the field's path, as the config reader names it, for
// a value the reader refuses there (out of range, or not whole for an integer); without, the
// value must have been checked so before (a sweep checks each axis value once, at parse)
enum class Check { none, as_reader };
void set_field(Scenario& sc, const FieldPath& p, double value, Check check = Check::none);

}  // namespace reinit
