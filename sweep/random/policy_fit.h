// `reinit policy fit`: a table phi_c policy from a force x phi_c (x phase) survival map. For
// each push (force, phase) the phi_c at the centre of the walking band along the phi_c axis
// (the longest contiguous run of walking cells, the first such run on a tie; its midpoint), or
// phi_c_normal where no phi_c walks; impulse = force x the map's push duration (the sum the
// integration applies, as the drive senses it).
#pragma once

#include <string>
#include <vector>

#include "core/io/config_io.h"

namespace reinit {

// the indices [first, last] of the longest run of true values (first on a tie); false if none
bool longest_run(const std::vector<bool>& walks, size_t& first, size_t& last);

// the policy object ({"type": "table", "impulse", "phase", "phi_c"}); ConfigError naming the
// map's field that does not fit (name: the map's file, for messages)
Json fit_table_policy(const Json& map, const std::string& name);

}  // namespace reinit
