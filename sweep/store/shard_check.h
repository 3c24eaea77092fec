// A map's cells carry checksums, and merge checks a shard map before taking its cells: its
// config against its config_hash, its axes and shape against its config, and each cell it owns
// against its checksum and against what a run can give (sweep/store/cell_check.h).
#pragma once

#include <functional>
#include <string>

#include "core/io/config_io.h"

namespace reinit {

// one checksum per cell (FNV-1a of its index and its values in `results`, 16 hex digits);
// null for a cell without a result
Json cell_checksums(const Json& results, size_t cells);

// ConfigError naming the file and the field or cell; assumes the layout check_shard_map checks
// shard_of gives the shard that owns each cell (i % count; an adaptive map's by box)
void check_shard_content(const Json& shard, const std::string& name, int index,
                         const std::function<size_t(size_t)>& shard_of);

}  // namespace reinit
