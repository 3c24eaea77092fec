// Survival maps as NetCDF-4 files (HDF5 underneath): the binary, columnar, compressed format for
// big maps (docs/sweep.md, "Formats"). Each results column is one deflated variable over the
// map's dimensions: one per axis or axis group for a grid, "sample" for a sampled map, "entry"
// for a shard's own cells (listed in the variable cell_index). The axes are coordinate
// variables; the rest of the JSON document (config, run, snapshots, markers, ...) is the global
// attribute reinit_header, beside format, reinit_version, git_commit and config_hash. A file
// reads back as the JSON document it was written from, value for value, so every check and
// merge of a JSON map holds for it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/io/config_io.h"

namespace reinit {

enum class MapFormat { json, netcdf };

// --format's value ("json" or "netcdf"; "" or "auto": by the output path, ".nc" is NetCDF);
// ConfigError naming option and the value otherwise
MapFormat map_format(const std::string& format, const std::string& path, const std::string& option);

// the file begins with the HDF5 signature (a NetCDF-4 file); false for anything unreadable
bool is_netcdf_file(const std::string& path);

// the map document (a sweep's, a shard's, a merge's, an adaptive one's) written as NetCDF-4,
// atomically as write_file_atomic does. ConfigError (nothing written) for a value the format
// cannot hold as it is; IoError when the write fails
void write_map_netcdf(const std::string& path, const Json& map);

// the document write_map_netcdf wrote; ConfigError naming the file and the variable or
// attribute for a file that is not such a map or is damaged
Json read_map_netcdf(const std::string& path);

// a survival map, shard or other result document from either format (JSON at most kMaxMapBytes)
Json read_result_file(const std::string& path);

// `reinit merge` of NetCDF shard maps into a NetCDF map, a block of cells at a time: memory
// follows the block and the shard count, not the cells. Each shard is checked as merge_shards
// checks it (fields, build, config, each cell's ownership, checksum and values) and the map is
// the one merge_shards gives, value for value. False (nothing written) when the shards need the
// whole-document merge: an adaptive map, or a shard stored whole (without cell_index).
// ConfigError for the problems merge_shards names. block_cells: the cells a block holds at most
// (0: a chunk of the output, 2^16 cells; tests take small blocks)
bool merge_map_netcdf_streaming(const std::vector<std::string>& shards, const std::string& out, bool mixed_builds,
                                size_t block_cells = 0);

}  // namespace reinit
