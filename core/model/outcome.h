// The outcome classes of a run and of a sweep cell: one table, by code. A run ends in one of the
// first four (Outcome in core/engine/simulate.h has the same codes); a sweep cell adds no_gait and
// undecided. The names are those of summaries, maps (outcome_classes) and plots; a journal line
// stores the code. scripts/reinit_plotlib.py colours these classes (a test checks the two agree).
#pragma once

#include <cstdint>
#include <string>

namespace reinit {

enum class OutcomeClass : std::uint8_t { walking, fell_forward, fell_backward, diverged, no_gait, undecided };

struct OutcomeInfo {
  OutcomeClass code;
  const char* name;
};

inline constexpr OutcomeInfo kOutcomes[] = {
    {OutcomeClass::walking, "walking"},
    {OutcomeClass::fell_forward, "fell_forward"},
    {OutcomeClass::fell_backward, "fell_backward"},
    {OutcomeClass::diverged, "diverged"},
    // the cell's model reached no steady gait to start from
    {OutcomeClass::no_gait, "no_gait"},
    // stop.duration ran out before the horizon, with the gait not back at the snapshot
    {OutcomeClass::undecided, "undecided"},
};
inline constexpr int kOutcomeCount = static_cast<int>(sizeof kOutcomes / sizeof kOutcomes[0]);

constexpr bool outcome_table_in_code_order() {
  for (int i = 0; i < kOutcomeCount; ++i)
    if (static_cast<int>(kOutcomes[i].code) != i) return false;
  return true;
}
static_assert(outcome_table_in_code_order(), "kOutcomes is indexed by code");

inline const char* outcome_class_name(OutcomeClass c) { return kOutcomes[static_cast<int>(c)].name; }

// the class with this name; false if there is none
inline bool outcome_from_name(const std::string& name, OutcomeClass& c) {
  for (const OutcomeInfo& o : kOutcomes)
    if (name == o.name) {
      c = o.code;
      return true;
    }
  return false;
}

// the class with this code (a journal line's); false if there is none
inline bool outcome_from_code(long long code, OutcomeClass& c) {
  if (code < 0 || code >= kOutcomeCount) return false;
  c = static_cast<OutcomeClass>(code);
  return true;
}

}  // namespace reinit
