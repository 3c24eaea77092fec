#include "sweep/store/map_netcdf.h"

#include <netcdf.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "core/io/error.h"
#include "core/io/file_io.h"
#include "core/model/outcome.h"
#include "sweep/sampling/sample.h"
#include "sweep/store/adaptive_columns.h"
#include "sweep/store/shard_check.h"
#include "sweep/store/shard_merge.h"
#include "sweep/store/survival_map.h"

namespace reinit {

namespace {

constexpr int kFormatVersion = 1;
constexpr size_t kChunkCells = size_t{1} << 16;  // a chunk (and a merge's block) of a map's variable [cells]
constexpr size_t kEntryChunk = size_t{1} << 12;  // a chunk of a shard's variable [entries]
constexpr size_t kMaxBlockCells = size_t{1} << 20;  // a merge's block at most [cells]
constexpr int kDeflate = 1;                       // bench/format_choice.py: level 4 is no smaller
constexpr double kNoCount = -2147483648.0;        // a count column's null, its _FillValue
constexpr const char* kChecksums = "cell_checksum";
constexpr const char* kIndex = "cell_index";
constexpr size_t kMaxHeaderBytes = size_t{1} << 30;

void nc_read_check(int status, const std::string& file, const std::string& what) {
  if (status != NC_NOERR) throw ConfigError(file, what + ": " + nc_strerror(status));
}
void nc_write_check(int status, const std::string& file, const std::string& what) {
  if (status != NC_NOERR) throw IoError(file, what + ": " + nc_strerror(status));
}

// an open NetCDF file, closed when it goes
class NcFile {
 public:
  NcFile() = default;
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;
  ~NcFile() {
    if (id_ >= 0) nc_close(id_);
  }
  void open(const std::string& path) {
    int id = -1;
    nc_read_check(nc_open(path.c_str(), NC_NOWRITE, &id), path, "not a NetCDF-4 map");
    id_ = id;
  }
  void create(const std::string& tmp, const std::string& name) {
    int id = -1;
    nc_write_check(nc_create(tmp.c_str(), NC_NETCDF4 | NC_NOCLOBBER, &id), name, "cannot write");
    id_ = id;
  }
  void close(const std::string& name) {
    const int id = id_;
    id_ = -1;
    nc_write_check(nc_close(id), name, "write failed");
  }
  int id() const { return id_; }

 private:
  int id_ = -1;
};

// how a results column is stored: the map's values as numbers of one NetCDF type
enum class Codec { outcome, reason, count, real, flag };

Codec codec_of(const std::string& col, const std::string& file) {
  if (col == "outcome" || col == "verified_fill") return Codec::outcome;
  if (col == "no_gait_reason") return Codec::reason;
  if (col == "bsps_survived" || col == "steps_to_recover") return Codec::count;
  if (col == "time_to_fall" || col == "distance" || col == "min_hip_height") return Codec::real;
  if (col == "simulated") return Codec::flag;
  throw ConfigError(file, "results." + col + ": not a column of a survival map (the NetCDF format holds the map's columns)");
}

nc_type nc_type_of(Codec c) { return c == Codec::count ? NC_INT : c == Codec::real ? NC_DOUBLE : NC_BYTE; }

// a map's value as stored; std::runtime_error for one the column cannot hold as it is
double encode(Codec c, const Json& v) {
  switch (c) {
    case Codec::outcome: {
      if (v.is_null()) return -1;
      OutcomeClass o;
      if (v.is_string() && outcome_from_name(v.get<std::string>(), o)) return static_cast<int>(o);
      throw std::runtime_error("not an outcome class");
    }
    case Codec::reason:
      if (v.is_null()) return 0;
      for (int r = 1; r < kNoGaitReasons; ++r)
        if (v.is_string() && v.get<std::string>() == no_gait_reason_text(static_cast<NoGaitReason>(r))) return r;
      throw std::runtime_error("not a no_gait reason");
    case Codec::count:
      if (v.is_null()) return kNoCount;
      if (v.is_number_integer() && v.get<long long>() > static_cast<long long>(kNoCount) && v.get<long long>() <= std::numeric_limits<int>::max())
        return static_cast<double>(v.get<long long>());
      throw std::runtime_error("not a count");
    case Codec::real:
      if (v.is_null()) return NAN;
      if (v.is_number_float() && std::isfinite(v.get<double>())) return v.get<double>();
      throw std::runtime_error("not a real number as a map writes it");
    case Codec::flag:
      if (v.is_null()) return -1;
      if (v.is_boolean()) return v.get<bool>() ? 1 : 0;
      throw std::runtime_error("not true, false or null");
  }
  return 0;
}

// the stored number's value in the map; std::runtime_error for one no map holds
Json decode(Codec c, double x) {
  switch (c) {
    case Codec::outcome: {
      if (x == -1) return nullptr;
      OutcomeClass o;
      if (outcome_from_code(static_cast<long long>(x), o)) return outcome_class_name(o);
      break;
    }
    case Codec::reason:
      if (x == 0) return nullptr;
      if (x >= 1 && x < kNoGaitReasons) return no_gait_reason_text(static_cast<NoGaitReason>(static_cast<int>(x)));
      break;
    case Codec::count:
      if (x == kNoCount) return nullptr;
      return static_cast<int>(x);
    case Codec::real:
      if (std::isnan(x)) return nullptr;
      if (std::isfinite(x)) return x;
      break;
    case Codec::flag:
      if (x == -1) return nullptr;
      if (x == 0 || x == 1) return x == 1;
      break;
  }
  throw std::runtime_error("not a value of the column: " + format_number(x));
}

// a checksum as stored (0: none, for a cell without a result)
unsigned long long encode_checksum(const Json& sum, bool has_result) {
  if (!has_result) {
    if (sum.is_null()) return 0;
    throw std::runtime_error("a checksum on a cell without a result");
  }
  const std::string s = sum.is_string() ? sum.get<std::string>() : "";
  if (s.size() != 16 || s.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("not a checksum of 16 hex digits");
  return std::strtoull(s.c_str(), nullptr, 16);
}

Json decode_checksum(unsigned long long v, bool has_result) {
  if (!has_result) return nullptr;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", v);
  return std::string(buf);
}

// a NetCDF name for a dimension or variable: '/' is not allowed in one
std::string nc_name(std::string s) {
  for (char& c : s)
    if (c == '/' || static_cast<unsigned char>(c) < 0x20) c = '_';
  if (s.empty() || s[0] == ' ') s = "_" + s;
  while (s.back() == ' ') s.back() = '_';
  return s;
}

// where a map's cells lie: one dimension per axis or group (a grid), "sample" (a sampled map),
// "entry" (the cells listed in cell_index: a shard)
struct Layout {
  enum Kind { grid, sample, entries } kind = grid;
  std::vector<std::string> dims;
  std::vector<size_t> shape;
  size_t count() const {
    size_t n = 1;
    for (size_t s : shape) n *= s;
    return n;
  }
};

std::string axis_dim_name(const Json& entry) {
  if (entry.contains("paths")) {
    const Json& names = entry.contains("names") && entry["names"].is_array() ? entry["names"] : entry["paths"];
    std::string d;
    for (const Json& n : names) d += (d.empty() ? "" : " + ") + (n.is_string() ? n.get<std::string>() : n.dump());
    return d;
  }
  const Json& n = entry.contains("name") && entry["name"].is_string() ? entry["name"] : entry.value("path", Json("axis"));
  return n.is_string() ? n.get<std::string>() : n.dump();
}

// of a map document or of a header (its results a list of names)
Layout layout_of(const Json& map, const std::string& file) {
  const auto need = [&](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw ConfigError(file, field + ": " + what);
  };
  need(map.is_object(), "(top level)", "not a survival map");
  need(map.contains("cells") && map["cells"].is_number_unsigned(), "cells", "missing or not a count");
  need(map.contains("axes") && map["axes"].is_array() && !map["axes"].empty(), "axes", "missing or empty");
  Layout lay;
  if (map.contains(kIndex)) {
    lay.kind = Layout::entries;
    lay.dims = {"entry"};
    lay.shape = {map[kIndex].is_array() ? map[kIndex].size() : 0};
    return lay;
  }
  if (map.contains("sample")) {
    lay.kind = Layout::sample;
    lay.dims = {"sample"};
    lay.shape = {map["cells"].get<size_t>()};
    return lay;
  }
  const Json& shape = map.contains("shape") ? map["shape"] : Json();
  need(shape.is_array() && shape.size() == map["axes"].size(), "shape", "missing or not one size per axis");
  for (size_t k = 0; k < shape.size(); ++k) {
    need(shape[k].is_number_unsigned(), "shape", "not a list of sizes");
    lay.shape.push_back(shape[k].get<size_t>());
    std::string d = nc_name(axis_dim_name(map["axes"][k]));
    for (size_t j = 0; j < lay.dims.size(); ++j)
      if (lay.dims[j] == d) d += " (" + std::to_string(k) + ")";
    lay.dims.push_back(d);
  }
  need(lay.count() == map["cells"].get<size_t>(), "shape", "its product is not cells");
  return lay;
}

// the axes a map's config gives (map_axes_of: a sample drawn again), or null when it gives none
Json axes_of_config(const Json& map) {
  if (!map.contains("config") || !map["config"].is_object()) return nullptr;
  try {
    return map_axes_of(map["config"]);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// the document without what the variables hold: results as its column names, checksums and
// cell_index as null, and axes as null when they are the ones config gives (read_header draws
// them again: the values are not stored twice, nor a sample's per-cell draws at all)
Json header_of(const Json& map) {
  Json h = Json::object();
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it.key() == "results") {
      Json names = Json::array();
      for (auto c = it.value().begin(); c != it.value().end(); ++c) names.push_back(c.key());
      h["results"] = names;
    } else if (it.key() == "cell_checksums" || it.key() == kIndex) {
      h[it.key()] = nullptr;
    } else if (it.key() == "axes" && axes_of_config(map) == it.value()) {
      h["axes"] = nullptr;
    } else {
      h[it.key()] = it.value();
    }
  }
  return h;
}

// ---- writing

std::vector<size_t> chunk_shape(const std::vector<size_t>& shape, size_t target) {
  std::vector<size_t> c(shape.size(), 1);
  size_t prod = 1;
  for (size_t k = shape.size(); k-- > 0;) {
    const size_t len = std::max<size_t>(shape[k], 1);
    if (prod * len <= target) {
      c[k] = len;
      prod *= len;
      continue;
    }
    c[k] = std::max<size_t>(1, target / prod);
    break;
  }
  return c;
}

struct Writer {
  int id;
  const std::string& file;
  std::vector<int> dimids;
  std::vector<size_t> chunk;

  int def_var(const std::string& name, nc_type type, const std::vector<int>& dims, const std::vector<size_t>& chunks) const {
    int v = -1;
    nc_write_check(nc_def_var(id, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &v), file, "variable " + name);
    if (!dims.empty()) {
      nc_write_check(nc_def_var_chunking(id, v, NC_CHUNKED, chunks.data()), file, "chunks of " + name);
      nc_write_check(nc_def_var_deflate(id, v, 1, 1, kDeflate), file, "compression of " + name);
      // no cache: every write covers whole chunks (a whole variable, or a merge's block)
      nc_write_check(nc_set_var_chunk_cache(id, v, 0, 0, 0.75f), file, "chunk cache of " + name);
    }
    return v;
  }
  int def_column(const std::string& name, nc_type type) const { return def_var(name, type, dimids, chunk); }
  void text(int var, const char* key, const std::string& value) const {
    nc_write_check(nc_put_att_text(id, var, key, value.size(), value.data()), file, std::string("attribute ") + key);
  }
};

void column_attributes(const Writer& w, int v, const std::string& name, Codec c) {
  switch (c) {
    case Codec::outcome: {
      std::vector<signed char> codes;
      std::string names;
      for (int k = 0; k < kOutcomeCount; ++k)
        codes.push_back(static_cast<signed char>(k)), names += (k ? " " : "") + std::string(kOutcomes[k].name);
      nc_write_check(nc_put_att_schar(w.id, v, "flag_values", NC_BYTE, codes.size(), codes.data()), w.file, "flag_values");
      w.text(v, "flag_meanings", names);
      w.text(v, "description", name == "outcome" ? "outcome class of the cell (-1: not run)"
                                                   : "the outcome a verification run gave the filled cell (-1: not verified)");
      return;
    }
    case Codec::reason: {
      const signed char codes[] = {0, 1, 2};
      nc_write_check(nc_put_att_schar(w.id, v, "flag_values", NC_BYTE, 3, codes), w.file, "flag_values");
      w.text(v, "flag_meanings", "none lost not_converged");
      w.text(v, "description", std::string("why the cell has no steady gait: 1 ") + no_gait_reason_text(NoGaitReason::lost) +
                                   ", 2 " + no_gait_reason_text(NoGaitReason::not_converged));
      return;
    }
    case Codec::count: {
      const int fill = static_cast<int>(kNoCount);
      nc_write_check(nc_def_var_fill(w.id, v, NC_FILL, &fill), w.file, "_FillValue of " + name);
      return;
    }
    case Codec::real: {
      const double fill = NAN;
      nc_write_check(nc_def_var_fill(w.id, v, NC_FILL, &fill), w.file, "_FillValue of " + name);
      return;
    }
    case Codec::flag: w.text(v, "description", "1: the cell was run, 0: filled from its face's corners, -1: not run"); return;
  }
}

void put_doubles(const Writer& w, int v, const std::vector<double>& x, const std::string& name) {
  if (!x.empty()) nc_write_check(nc_put_var_double(w.id, v, x.data()), w.file, "writing " + name);
}

// the axes' values as coordinate variables (a grid: along their dimensions; a sample: per cell)
void write_coordinates(const Writer& w, const Json& map, const Layout& lay) {
  std::vector<std::string> taken;
  for (auto c = map["results"].begin(); c != map["results"].end(); ++c) taken.push_back(c.key());
  taken.push_back(kChecksums);
  taken.push_back(kIndex);
  const auto put = [&](const std::string& name, int dim, const Json& values, const Json& entry, const std::string& group) {
    const std::string nm = nc_name(name);
    if (std::find(taken.begin(), taken.end(), nm) != taken.end()) return;  // the header holds it
    std::vector<double> x;
    for (const Json& v : values) {
      if (!v.is_number()) return;  // not a number: the header holds it
      x.push_back(v.get<double>());
    }
    taken.push_back(nm);
    const int v = w.def_var(nm, NC_DOUBLE, {w.dimids[static_cast<size_t>(dim)]}, {std::max<size_t>(1, std::min(x.size(), kChunkCells))});
    if (entry.contains("path") && entry["path"].is_string()) w.text(v, "path", entry["path"].get<std::string>());
    if (entry.contains("unit") && entry["unit"].is_string()) w.text(v, "units", entry["unit"].get<std::string>());
    if (!group.empty()) w.text(v, "axis_group", group);
    put_doubles(w, v, x, nm);
  };
  const Json& axes = map["axes"];
  for (size_t k = 0; k < axes.size(); ++k) {
    const Json& e = axes[k];
    const int dim = lay.kind == Layout::grid ? static_cast<int>(k) : 0;
    if (e.contains("paths") && e.contains("points") && e["points"].is_array()) {
      const Json& names = e.contains("names") ? e["names"] : e["paths"];
      for (size_t m = 0; m < names.size(); ++m) {
        Json col = Json::array();
        for (const Json& p : e["points"]) col.push_back(p.is_array() && m < p.size() ? p[m] : Json());
        Json member = {{"path", e["paths"][m]}};
        put(names[m].is_string() ? names[m].get<std::string>() : names[m].dump(), dim, col, member, lay.dims[static_cast<size_t>(dim)]);
      }
    } else if (e.contains("values") && e["values"].is_array()) {
      put(lay.kind == Layout::grid ? lay.dims[k] : axis_dim_name(e), dim, e["values"], e, "");
    }
  }
}

void write_global_attributes(const Writer& w, const Json& map) {
  w.text(NC_GLOBAL, "format", "reinit-survival-map");
  nc_write_check(nc_put_att_int(w.id, NC_GLOBAL, "format_version", NC_INT, 1, &kFormatVersion), w.file, "format_version");
  for (const char* k : {"reinit_version", "git_commit", "config_hash"})
    if (map.contains(k) && map[k].is_string()) w.text(NC_GLOBAL, k, map[k].get<std::string>());
  const unsigned long long cells = map["cells"].get<unsigned long long>();
  nc_write_check(nc_put_att_ulonglong(w.id, NC_GLOBAL, "cells", NC_UINT64, 1, &cells), w.file, "cells");
  w.text(NC_GLOBAL, "reinit_header", header_of(map).dump());
}

// the stored numbers of every column, checksum and listed cell; ConfigError naming the entry
struct Encoded {
  std::vector<std::string> names;
  std::vector<Codec> codecs;
  std::vector<std::vector<double>> columns;
  std::vector<unsigned long long> checksums, index;
};

Encoded encode_map(const Json& map, const Layout& lay, const std::string& file) {
  if (!map.contains("results") || !map["results"].is_object() || !map["results"].contains("outcome"))
    throw ConfigError(file, "results: missing or without outcome");
  const size_t n = lay.count();
  Encoded e;
  for (auto c = map["results"].begin(); c != map["results"].end(); ++c) {
    const Codec codec = codec_of(c.key(), file);
    if (!c.value().is_array() || c.value().size() != n)
      throw ConfigError(file, "results." + c.key() + ": not an array of " + std::to_string(n) + " cells");
    std::vector<double> x(n);
    for (size_t k = 0; k < n; ++k) try {
        x[k] = encode(codec, c.value()[k]);
      } catch (const std::exception& ex) {
        throw ConfigError(file, "results." + c.key() + "[" + std::to_string(k) + "]: " + c.value()[k].dump() + " is " + ex.what());
      }
    e.names.push_back(c.key());
    e.codecs.push_back(codec);
    e.columns.push_back(std::move(x));
  }
  const Json& sums = map.contains("cell_checksums") ? map["cell_checksums"] : Json();
  if (!sums.is_array() || sums.size() != n) throw ConfigError(file, "cell_checksums: not an array of " + std::to_string(n) + " cells");
  for (size_t k = 0; k < n; ++k) try {
      e.checksums.push_back(encode_checksum(sums[k], !map["results"]["outcome"][k].is_null()));
    } catch (const std::exception& ex) {
      throw ConfigError(file, "cell_checksums[" + std::to_string(k) + "]: " + sums[k].dump() + ": " + ex.what());
    }
  if (lay.kind == Layout::entries)
    for (const Json& i : map[kIndex]) {
      if (!i.is_number_unsigned()) throw ConfigError(file, "cell_index: " + i.dump() + " is not a cell index");
      e.index.push_back(i.get<unsigned long long>());
    }
  return e;
}

// the dimensions, and the variables' chunks of about chunk_cells cells
Writer define_dims(int id, const std::string& file, const Layout& lay, size_t chunk_cells) {
  Writer w{id, file, {}, chunk_shape(lay.shape, chunk_cells)};
  for (size_t k = 0; k < lay.dims.size(); ++k) {
    int d = -1;
    nc_write_check(nc_def_dim(id, lay.dims[k].c_str(), lay.shape[k], &d), file, "dimension " + lay.dims[k]);
    w.dimids.push_back(d);
  }
  return w;
}

void make_map_file(const std::string& tmp, const std::string& file, const Json& map, const Layout& lay, const Encoded& e) {
  NcFile f;
  f.create(tmp, file);
  const Writer w = define_dims(f.id(), file, lay, lay.kind == Layout::entries ? kEntryChunk : kChunkCells);
  if (lay.kind != Layout::entries) write_coordinates(w, map, lay);  // a shard's cells: by cell_index
  for (size_t c = 0; c < e.names.size(); ++c) {
    const int v = w.def_column(e.names[c], nc_type_of(e.codecs[c]));
    column_attributes(w, v, e.names[c], e.codecs[c]);
    put_doubles(w, v, e.columns[c], e.names[c]);
  }
  const int sums = w.def_column(kChecksums, NC_UINT64);
  w.text(sums, "description", "FNV-1a checksum of the cell's index and values (0: no result); reinit merge checks it");
  if (!e.checksums.empty()) nc_write_check(nc_put_var_ulonglong(w.id, sums, e.checksums.data()), file, "writing cell_checksum");
  if (lay.kind == Layout::entries) {
    const int idx = w.def_column(kIndex, NC_UINT64);
    w.text(idx, "description", "the map's cell index of each entry (the shard's own cells, ascending)");
    if (!e.index.empty()) nc_write_check(nc_put_var_ulonglong(w.id, idx, e.index.data()), file, "writing cell_index");
  }
  write_global_attributes(w, map);
  f.close(file);
}

// ---- reading

std::string read_text_attribute(int id, const char* key, const std::string& file) {
  size_t len = 0;
  nc_read_check(nc_inq_attlen(id, NC_GLOBAL, key, &len), file, std::string("attribute ") + key);
  if (len > kMaxHeaderBytes) throw ConfigError(file, std::string("attribute ") + key + ": larger than 1 GiB");
  nc_type type;
  nc_read_check(nc_inq_atttype(id, NC_GLOBAL, key, &type), file, std::string("attribute ") + key);
  if (type != NC_CHAR) throw ConfigError(file, std::string("attribute ") + key + ": not text");
  std::string s(len, '\0');
  if (len) nc_read_check(nc_get_att_text(id, NC_GLOBAL, key, s.data()), file, std::string("attribute ") + key);
  return s;
}

// the header, checked to be a survival map's; a sampled map's axis values drawn again
Json read_header(int id, const std::string& file) {
  if (read_text_attribute(id, "format", file) != "reinit-survival-map")
    throw ConfigError(file, "attribute format: not a reinit survival map");
  int version = 0;
  nc_read_check(nc_get_att_int(id, NC_GLOBAL, "format_version", &version), file, "attribute format_version");
  if (version != kFormatVersion)
    throw ConfigError(file, "format_version " + std::to_string(version) + ": this reinit reads version " + std::to_string(kFormatVersion));
  Json h = parse_json_strict(read_text_attribute(id, "reinit_header", file), file + " (attribute reinit_header)");
  if (!h.is_object() || !h.contains("results") || !h["results"].is_array())
    throw ConfigError(file, "reinit_header: not a survival map's header (results lists the columns)");
  for (const Json& n : h["results"])
    if (!n.is_string()) throw ConfigError(file, "reinit_header.results: not a list of column names");
  if (h.contains("axes") && h["axes"].is_null()) {  // the config's (header_of)
    h["axes"] = axes_of_config(h);
    if (h["axes"].is_null()) throw ConfigError(file, "reinit_header.config: not a sweep's config (its axes cannot be made again)");
  }
  return h;
}

// a variable of the given type over `n` entries in all
int column_var(int id, const std::string& name, nc_type want, size_t n, const std::string& file) {
  int v = -1;
  nc_read_check(nc_inq_varid(id, name.c_str(), &v), file, "variable " + name);
  nc_type type;
  int ndims = 0;
  nc_read_check(nc_inq_var(id, v, nullptr, &type, &ndims, nullptr, nullptr), file, "variable " + name);
  std::vector<int> dims(static_cast<size_t>(ndims));
  nc_read_check(nc_inq_vardimid(id, v, dims.data()), file, "variable " + name);
  size_t total = 1;
  for (int d : dims) {
    size_t len = 0;
    nc_read_check(nc_inq_dimlen(id, d, &len), file, "variable " + name);
    total *= len;
  }
  if (type != want) throw ConfigError(file, "variable " + name + ": not of the type the format stores it as");
  if (total != n) throw ConfigError(file, "variable " + name + ": " + std::to_string(total) + " entries, not " + std::to_string(n));
  return v;
}

size_t entry_count(int id, const Json& h, const std::string& file) {
  if (!h.contains(kIndex)) return h.contains("cells") && h["cells"].is_number_unsigned() ? h["cells"].get<size_t>() : 0;
  int d = -1;
  size_t len = 0;
  nc_read_check(nc_inq_dimid(id, "entry", &d), file, "dimension entry");
  nc_read_check(nc_inq_dimlen(id, d, &len), file, "dimension entry");
  return len;
}

// entries [start, start + n) of a one-dimensional variable, or (whole) all of any variable;
// the stored numbers are left in x
Json read_column(int id, const std::string& name, int var, size_t start, size_t n, bool whole, const std::string& file,
                 std::vector<double>& x) {
  const Codec codec = codec_of(name, file);
  x.assign(n, 0.0);
  if (n)
    nc_read_check(whole ? nc_get_var_double(id, var, x.data()) : nc_get_vara_double(id, var, &start, &n, x.data()), file,
                  "variable " + name);
  Json out = Json::array();
  auto& arr = out.get_ref<Json::array_t&>();
  arr.reserve(n);
  for (size_t k = 0; k < n; ++k) try {
      arr.push_back(decode(codec, x[k]));
    } catch (const std::exception& e) {
      throw ConfigError(file, "variable " + name + "[" + std::to_string(start + k) + "]: " + e.what());
    }
  return out;
}

std::vector<unsigned long long> read_u64(int id, int var, size_t start, size_t n, bool whole, const std::string& file, const char* name) {
  std::vector<unsigned long long> x(n);
  if (n)
    nc_read_check(whole ? nc_get_var_ulonglong(id, var, x.data()) : nc_get_vara_ulonglong(id, var, &start, &n, x.data()), file,
                  std::string("variable ") + name);
  return x;
}

// entries [start, start + n) of a file whose variables are one-dimensional (a shard, a sample)
// or read whole (start 0, n all): results, cell_checksums and (listed) cell_index as a map has them
struct Entries {
  Json results = Json::object(), checksums = Json::array(), index = Json::array();
  std::vector<std::vector<double>> stored;  // per column, the numbers as stored
  std::vector<unsigned long long> stored_sums;
};

struct OpenMap {
  int id;
  std::string file;
  Json header;
  size_t entries;
  std::vector<int> vars;  // per results column
  int sums = -1, index = -1;
};

// the variables of an open file whose header is known
OpenMap resolve(int id, const std::string& file, Json header) {
  OpenMap m{id, file, std::move(header), 0, {}, -1, -1};
  m.entries = entry_count(id, m.header, file);
  for (const Json& n : m.header["results"])
    m.vars.push_back(column_var(id, n.get<std::string>(), nc_type_of(codec_of(n.get<std::string>(), file)), m.entries, file));
  m.sums = column_var(id, kChecksums, NC_UINT64, m.entries, file);
  if (m.header.contains(kIndex)) m.index = column_var(id, kIndex, NC_UINT64, m.entries, file);
  return m;
}

OpenMap inspect(int id, const std::string& file) { return resolve(id, file, read_header(id, file)); }

Entries read_entries(const OpenMap& m, size_t start, size_t n) {
  const bool whole = start == 0 && n == m.entries;
  Entries e;
  e.stored.resize(m.vars.size());
  for (size_t c = 0; c < m.vars.size(); ++c) {
    const std::string name = m.header["results"][c].get<std::string>();
    e.results[name] = read_column(m.id, name, m.vars[c], start, n, whole, m.file, e.stored[c]);
  }
  if (!e.results.contains("outcome")) throw ConfigError(m.file, "reinit_header.results: no outcome column");
  e.stored_sums = read_u64(m.id, m.sums, start, n, whole, m.file, kChecksums);
  for (size_t k = 0; k < n; ++k) e.checksums.push_back(decode_checksum(e.stored_sums[k], !e.results["outcome"][k].is_null()));
  if (m.index >= 0)
    for (unsigned long long i : read_u64(m.id, m.index, start, n, whole, m.file, kIndex)) e.index.push_back(i);
  return e;
}

Json assemble(const Json& header, Entries&& e) {
  Json out = Json::object();
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == "results") out["results"] = std::move(e.results);
    else if (it.key() == "cell_checksums") out["cell_checksums"] = std::move(e.checksums);
    else if (it.key() == kIndex) out[kIndex] = std::move(e.index);
    else out[it.key()] = it.value();
  }
  return out;
}

}  // namespace

MapFormat map_format(const std::string& format, const std::string& path, const std::string& option) {
  if (format == "json") return MapFormat::json;
  if (format == "netcdf") return MapFormat::netcdf;
  if (!format.empty() && format != "auto")
    throw ConfigError(option, "'" + format + "' is not a map format: json, netcdf or auto (by the output's name: .nc is NetCDF)");
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".nc") == 0 ? MapFormat::netcdf : MapFormat::json;
}

bool is_netcdf_file(const std::string& path) {
  struct stat st {};
  if (path == "-" || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char head[8] = {};
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return n == 8 && std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0;
}

void write_map_netcdf(const std::string& path, const Json& map) {
  const Layout lay = layout_of(map, path);
  const Encoded e = encode_map(map, lay, path);  // every value checked before a file is made
  write_file_atomic_by(path, [&](const std::string& tmp) { make_map_file(tmp, path, map, lay, e); });
}

Json read_map_netcdf(const std::string& path) {
  if (!is_netcdf_file(path)) throw ConfigError(path, "not a NetCDF-4 file (a regular file beginning with the HDF5 signature)");
  NcFile f;
  f.open(path);
  const OpenMap m = inspect(f.id(), path);
  return assemble(m.header, read_entries(m, 0, m.entries));
}

Json read_result_file(const std::string& path) {
  return is_netcdf_file(path) ? read_map_netcdf(path) : read_json_file(path, kMaxMapBytes);
}

// ---- the streaming merge

namespace {

// a shard as the merge reads it: its header once, its file opened again for each block (an
// open file costs about a megabyte of HDF5's caches: a thousand shards open at once would not
// be a bounded merge)
struct ShardReader {
  OpenMap map{-1, "", Json(), 0, {}, -1, -1};  // the header, the entries; id: not open
  int index = 0;
  size_t cursor = 0;
};

// the block of cells from flat index a: whole rows of the first dimension whose rows fit in
// `target` cells (a hyperslab: start and count per dimension), `len` cells in all
struct Block {
  std::vector<size_t> start, count;
  size_t len = 0;
};

Block block_at(const std::vector<size_t>& shape, size_t a, size_t target) {
  const size_t m = shape.size();
  std::vector<size_t> tail(m, 1);
  for (size_t k = m - 1; k-- > 0;) tail[k] = tail[k + 1] * shape[k + 1];
  size_t d = 0;
  while (tail[d] > target) ++d;
  Block b;
  b.start.assign(m, 0);
  b.count.assign(m, 1);
  size_t rem = a;
  for (size_t k = 0; k <= d; ++k) b.start[k] = rem / tail[k], rem %= tail[k];
  b.count[d] = std::min(std::max<size_t>(target / tail[d], 1), shape[d] - b.start[d]);
  for (size_t k = d + 1; k < m; ++k) b.count[k] = shape[k];
  b.len = b.count[d] * tail[d];
  return b;
}

// while it lives, files opened get a small chunk cache per variable (a few chunks of a shard)
class SmallChunkCache {
 public:
  SmallChunkCache() {
    nc_get_chunk_cache(&size_, &nelems_, &preemption_);
    nc_set_chunk_cache(2 * 8 * kEntryChunk, 7, 0.75f);
  }
  SmallChunkCache(const SmallChunkCache&) = delete;
  SmallChunkCache& operator=(const SmallChunkCache&) = delete;
  ~SmallChunkCache() { nc_set_chunk_cache(size_, nelems_, preemption_); }

 private:
  size_t size_ = 0, nelems_ = 0;
  float preemption_ = 0;
};

// the shards opened and checked as merge_shards checks their fields; false: not streamable
bool open_shards(const std::vector<std::string>& paths, std::vector<std::unique_ptr<ShardReader>>& shards, bool mixed, int& count) {
  std::vector<Json> headers;
  const SmallChunkCache small;  // the shards are read once, in order
  for (const std::string& p : paths) {
    auto s = std::make_unique<ShardReader>();
    NcFile f;
    f.open(p);
    s->map = inspect(f.id(), p);
    s->map.id = -1;
    const Json& h = s->map.header;
    if (!h.contains(kIndex) || is_adaptive_map(h)) return false;
    check_shard_fields(h, p, "cells");
    if (!shards.empty() && h["results"] != shards[0]->map.header["results"])
      throw ConfigError(p, "reinit_header.results: other columns than " + paths[0] + "'s");
    s->index = h["run"]["shard"]["index"].get<int>();
    headers.push_back(h);
    shards.push_back(std::move(s));
  }
  count = check_shard_set(headers, paths, "cells", mixed).count;
  for (size_t s = 0; s < shards.size(); ++s) check_shard_config(shards[s]->map.header, paths[s]);
  return true;
}

// the merged document's header: the first shard's, its run summed, snapshots from every shard
Json merged_header(const std::vector<std::unique_ptr<ShardReader>>& shards, int count) {
  std::vector<Json> headers;
  for (const auto& s : shards) headers.push_back(s->map.header);
  Json out = headers[0];
  out.erase(kIndex);
  merge_snapshots(out, headers);
  out["run"] = merged_run(headers, count);
  return out;
}

// shard s's entries for the cells of [a, a + len) it owns (i % count == its index), checked as
// merge_shards checks them; each placed at its cell's offset in the block's columns
void take_block(ShardReader& s, size_t a, size_t len, int count, std::vector<std::vector<double>>& cols,
                std::vector<unsigned long long>& sums, std::vector<size_t>& outcomes) {
  const size_t c = static_cast<size_t>(count), own = static_cast<size_t>(s.index);
  const size_t first = a + (own + c - a % c) % c;
  const size_t n = first < a + len ? (a + len - 1 - first) / c + 1 : 0;
  const std::string& nm = s.map.file;
  if (s.cursor + n > s.map.entries)
    throw ConfigError(nm, "cell " + std::to_string(first + (s.map.entries - s.cursor) * c) +
                              " has no result: the shard did not finish (or lost the cell)");
  NcFile f;
  f.open(nm);
  Entries e = read_entries(resolve(f.id(), nm, s.map.header), s.cursor, n);
  for (size_t k = 0; k < n; ++k) {
    const size_t want = first + k * c;
    if (e.index[k].get<size_t>() != want)
      throw ConfigError(nm, "cell_index[" + std::to_string(s.cursor + k) + "]: " + e.index[k].dump() + " where the shard's next cell is " +
                                std::to_string(want) + " (cells are listed once, ascending, each its own)");
  }
  Json block = {{"cells", s.map.header["cells"]}, {"results", std::move(e.results)}, {"cell_checksums", std::move(e.checksums)},
                {kIndex, std::move(e.index)}};
  check_shard_cells(block, nm, s.index, [c](size_t i) { return i % c; });
  for (size_t k = 0; k < n; ++k) {
    const size_t at = first + k * c - a;
    const Json& res = block["results"];
    if (res["outcome"][k].is_null())
      throw ConfigError(nm, "cell " + std::to_string(first + k * c) + " has no result: the shard did not finish (or lost the cell)");
    for (size_t col = 0; col < cols.size(); ++col) cols[col][at] = e.stored[col][k];  // checked above, copied as stored
    sums[at] = e.stored_sums[k];
    OutcomeClass o = OutcomeClass::walking;
    outcome_from_name(res["outcome"][k].get<std::string>(), o);  // a class name: checked above
    ++outcomes[static_cast<size_t>(o)];
  }
  s.cursor += n;
}

void stream_cells(const Writer& w, std::vector<std::unique_ptr<ShardReader>>& shards, const Layout& lay, int count,
                  const std::vector<int>& vars, int sum_var, std::vector<size_t>& outcomes, size_t block_cells) {
  const size_t n = lay.count();
  for (size_t a = 0; a < n;) {
    const Block b = block_at(lay.shape, a, block_cells);
    std::vector<std::vector<double>> cols(vars.size(), std::vector<double>(b.len));
    std::vector<unsigned long long> sums(b.len);
    for (auto& s : shards) take_block(*s, a, b.len, count, cols, sums, outcomes);
    for (size_t c = 0; c < vars.size(); ++c)
      nc_write_check(nc_put_vara_double(w.id, vars[c], b.start.data(), b.count.data(), cols[c].data()), w.file, "writing cells");
    nc_write_check(nc_put_vara_ulonglong(w.id, sum_var, b.start.data(), b.count.data(), sums.data()), w.file, "writing cells");
    a += b.len;
  }
  for (auto& s : shards)
    if (s->cursor != s->map.entries)
      throw ConfigError(s->map.file, "cell_index: lists " + std::to_string(s->map.entries) + " cells where the shard owns " +
                                         std::to_string(s->cursor));
}

void make_merged_file(const std::string& tmp, const std::string& file, Json& out, std::vector<std::unique_ptr<ShardReader>>& shards,
                      int count, size_t block_cells) {
  const Layout lay = layout_of(out, file);
  NcFile f;
  f.create(tmp, file);
  const Writer w = define_dims(f.id(), file, lay, block_cells);  // a block: whole chunks
  Json coords = out;
  coords["results"] = Json::object();
  for (const Json& nm : out["results"]) coords["results"][nm.get<std::string>()] = nullptr;
  write_coordinates(w, coords, lay);
  std::vector<int> vars;
  for (const Json& nm : out["results"]) {
    const std::string name = nm.get<std::string>();
    const Codec codec = codec_of(name, file);
    vars.push_back(w.def_column(name, nc_type_of(codec)));
    column_attributes(w, vars.back(), name, codec);
  }
  const int sums = w.def_column(kChecksums, NC_UINT64);
  w.text(sums, "description", "FNV-1a checksum of the cell's index and values (0: no result); reinit merge checks it");
  std::vector<size_t> outcomes(static_cast<size_t>(kOutcomeCount), 0);
  stream_cells(w, shards, lay, count, vars, sums, outcomes, block_cells);
  if (coords.contains("sample")) coords["basin_stability"] = basin_stability_of(outcomes);
  write_global_attributes(w, coords);  // the header: coords has the columns' names and no values
  f.close(file);
}

}  // namespace

namespace {
// a merge's block: a chunk of each shard's file (each read once), within [kChunkCells, kMaxBlockCells]
size_t merge_block(int count) {
  return std::min(kMaxBlockCells, std::max(kChunkCells, static_cast<size_t>(count) * kEntryChunk));
}
}  // namespace

bool merge_map_netcdf_streaming(const std::vector<std::string>& paths, const std::string& out_path, bool mixed_builds,
                                size_t block_cells) {
  if (paths.empty()) throw ConfigError("merge", "no shard maps given");
  std::vector<std::unique_ptr<ShardReader>> shards;
  int count = 0;
  if (!open_shards(paths, shards, mixed_builds, count)) return false;
  Json out = merged_header(shards, count);
  write_file_atomic_by(out_path, [&](const std::string& tmp) { make_merged_file(tmp, out_path, out, shards, count,
                     block_cells ? block_cells : merge_block(count));
  });
  return true;
}

}  // namespace reinit
