// A map's cells carry checksums, and merge checks a shard map before taking its cells: its
// config against its config_hash, its axes and shape against its config, and each cell it owns
// against its checksum and against what a run can give (sweep/store/cell_check.h).
#pragma once

#include <functional>
#include <string>

#include "core/io/config_io.h"

namespace reinit {

// The cells a map document stores. A shard map as `reinit sweep --shard` writes it holds only
// its own cells: `cell_index` lists them (ascending), and every results column and
// cell_checksums has one entry per listed cell, so its size follows its own cells. A whole map,
// and a shard map made in memory (map_to_json), has no cell_index: entry k is cell k.
struct StoredCells {
  const Json* index = nullptr;  // the map's cell_index, or null
  size_t count = 0;             // entries per column
  size_t cell(size_t k) const { return index ? (*index)[k].get<size_t>() : k; }
};
// of a map whose cell_index (if any) check_cell_index has passed
StoredCells stored_cells(const Json& map);
// cell_index, if present: an array of cell indices below `cells`, strictly ascending;
// ConfigError naming the file
void check_cell_index(const Json& map, size_t cells, const std::string& name);

// one checksum per stored entry (FNV-1a of the cell's index and its values in `results`, 16
// hex digits; the same for a cell whether or not the map is compact); null for a cell without
// a result. index: the map's cell_index (null: entry k is cell k)
Json cell_checksums(const Json& results, size_t entries, const Json* index = nullptr);

// ConfigError naming the file and the field or cell; assumes the layout check_shard_map checks
// shard_of gives the shard that owns each cell (i % count; an adaptive map's by box)
void check_shard_content(const Json& shard, const std::string& name, int index,
                         const std::function<size_t(size_t)>& shard_of);
// its two halves, for a merge that reads a shard's cells a block at a time: the config against
// config_hash and the axes, shape and cells against the config; and the stored cells (each
// owned, its checksum, its values), of a document whose cell_index lists the block's cells
void check_shard_config(const Json& shard, const std::string& name);
void check_shard_cells(const Json& shard, const std::string& name, int index,
                       const std::function<size_t(size_t)>& shard_of);

}  // namespace reinit
