// What every merge of shard documents (survival maps, critical curves) checks and combines:
// the shards of one run, each once, made by one build; their run counters summed.
#pragma once

#include <string>
#include <vector>

#include "core/io/config_io.h"

namespace reinit {

struct ShardSet {
  int count = 0;               // shards the run was split into
  std::vector<size_t> doc_of;  // the document holding each shard index
};

// the fields every shard document has, with their types: config_hash, the size field (cells
// or points), run.shard, the run counters; ConfigError naming the file and field
void check_shard_fields(const Json& j, const std::string& name, const char* size_field);

// checks those fields and the build (reinit_version, git_commit) of every document, then that
// they are all shards of one run, each once; ConfigError naming the file and the field
ShardSet check_shard_set(const std::vector<Json>& docs, const std::vector<std::string>& names,
                         const char* size_field, bool mixed_builds);

// the merged documents' run block (from the first): times and counters summed, the largest
// peak RSS, rk4_steps null when a shard lacks it, shard null, merged_from the shard count
Json merged_run(const std::vector<Json>& docs, int count);

// snapshots a shard did not compute (null) taken from the shards that did
void merge_snapshots(Json& out, const std::vector<Json>& docs);

}  // namespace reinit
