// reinit._core: the commands of cli/api.h in-process for the Python package (python/reinit).
// Documents cross as Python objects built from the same JSON the CLI writes (no text in
// between), the trajectory as one NumPy array. The GIL is released while C++ runs; SIGINT and
// SIGTERM stop a batch run as they stop the CLI (its journal kept), then KeyboardInterrupt.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>

#include "cli/api.h"
#include "cli/commands.h"
#include "core/engine/snapshot.h"
#include "core/model/field_docs.h"
#include "core/model/overrides.h"
#include "core/physics/lanes.h"

namespace py = pybind11;
using reinit::ConfigError;
using reinit::Json;

namespace {

constexpr int kMaxDepth = 200;

// a Python value as JSON: dict (str keys), list/tuple, str, bool, int, finite float, None;
// ConfigError naming the path for anything else
Json to_json_value(const py::handle& o, const std::string& path, int depth) {
  const std::string where = path.empty() ? "(top level)" : path;
  if (depth > kMaxDepth) throw ConfigError(where, "nested deeper than " + std::to_string(kMaxDepth) + " levels");
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) {
    try {  // as nlohmann's parser types them: unsigned when not negative
      if (o.cast<py::int_>() >= py::int_(0)) return o.cast<unsigned long long>();
      return o.cast<long long>();
    } catch (const py::cast_error&) {
      throw ConfigError(where, "integer " + py::str(o).cast<std::string>() + " is too large");
    }
  }
  if (py::isinstance<py::float_>(o)) {
    const double v = o.cast<double>();
    if (!std::isfinite(v)) throw ConfigError(where, "expected a finite number, got " + py::str(o).cast<std::string>());
    return v;
  }
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    Json j = Json::object();
    for (const auto& kv : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(kv.first))
        throw ConfigError(where, "keys must be strings, got " + py::repr(kv.first).cast<std::string>());
      const std::string k = kv.first.cast<std::string>();
      j[k] = to_json_value(kv.second, path.empty() ? k : path + "." + k, depth + 1);
    }
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    Json j = Json::array();
    size_t i = 0;
    for (const auto& e : o) j.push_back(to_json_value(e, path + "[" + std::to_string(i++) + "]", depth + 1));
    return j;
  }
  // NumPy scalars and the like: a number if it converts to one
  if (py::hasattr(o, "__float__") && !py::isinstance<py::str>(o)) {
    const std::string kind = py::hasattr(o, "dtype") ? py::str(o.attr("dtype").attr("kind")).cast<std::string>() : "";
    if (kind == "i" || kind == "u") return to_json_value(o.attr("__int__")(), path, depth);
    if (kind == "b") return o.attr("__bool__")().cast<bool>();
    return to_json_value(py::float_(o.attr("__float__")()), path, depth);
  }
  throw ConfigError(where, "expected a JSON value (dict, list, str, number, bool, None), got " +
                               py::str(o.get_type().attr("__name__")).cast<std::string>());
}

py::object to_python(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return py::none();
    case Json::value_t::boolean: return py::bool_(j.get<bool>());
    case Json::value_t::number_integer: return py::int_(j.get<long long>());
    case Json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case Json::value_t::number_float: return py::float_(j.get<double>());
    case Json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list l(j.size());
      for (size_t i = 0; i < j.size(); ++i) l[i] = to_python(j[i]);
      return std::move(l);
    }
    case Json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    default: return py::none();
  }
}

// the config document: a path read as the CLI reads it, or a dict; then the overrides
Json config_document(const py::object& config, const py::dict& sets) {
  Json doc = py::isinstance<py::str>(config) ? reinit::read_json_file(config.cast<std::string>())
                                             : to_json_value(config, "", 0);
  for (const auto& kv : sets) {
    if (!py::isinstance<py::str>(kv.first))
      throw ConfigError("set", "keys must be field paths (str), got " + py::repr(kv.first).cast<std::string>());
    const std::string p = kv.first.cast<std::string>();
    reinit::apply_override(doc, p, to_json_value(kv.second, p, 0), "set " + p);
  }
  return doc;
}

// progress from C++ worker threads to a Python callable: at most every 0.1 s (and the last
// call), under the GIL; a callback that raises stops the run and its error is raised after
struct PyProgress {
  explicit PyProgress(py::object f) : fn(std::move(f)) {}
  py::object fn;
  std::mutex mu;
  double last = -1e9;
  std::optional<py::error_already_set> error;

  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void operator()(size_t done, size_t total) {
    if (fn.is_none()) return;
    std::lock_guard<std::mutex> lock(mu);
    const double t = now();
    if (error || (done < total && t - last < 0.1)) return;
    last = t;
    py::gil_scoped_acquire gil;
    try {
      fn(done, total);
    } catch (py::error_already_set& e) {
      error.emplace(std::move(e));
      reinit::cli::StopSignals::request_stop();
    }
  }
  std::function<void(size_t, size_t)> callback() {
    if (fn.is_none()) return nullptr;
    return [this](size_t d, size_t t) { (*this)(d, t); };
  }
};

// a batch run under the stop signals with the GIL released; KeyboardInterrupt when a signal
// stopped it, the callback's error when it raised
template <class Run>
auto run_stoppable(PyProgress& progress, const Run& run) {
  std::optional<decltype(run(nullptr))> out;
  {
    py::gil_scoped_release nogil;
    const reinit::cli::StopSignals signals;
    out.emplace(run(signals.flag()));
  }
  if (progress.error) throw std::move(*progress.error);
  return std::move(*out);
}

[[noreturn]] void raise_interrupt(const std::string& journal) {
  PyErr_SetString(PyExc_KeyboardInterrupt,
                  journal.empty() ? "stopped (no journal: pass journal= to keep finished work)"
                                  : ("stopped; the journal " + journal + " keeps the finished work: call again to resume").c_str());
  throw py::error_already_set();
}

reinit::SweepOptions batch_options(int threads, const std::string& engine, const std::string& simd,
                                   const std::string& shard, const std::string& journal, bool no_prefix) {
  reinit::SweepOptions opt;
  opt.journal_path = journal;
  opt.shard = shard.empty() ? reinit::Shard{} : reinit::cli::parse_shard(shard);
  opt.sharded = !shard.empty();
  opt.threads = reinit::cli::thread_count(threads);
  opt.share_prefixes = !no_prefix;
  opt.engine = reinit::cli::engine_from_options(engine, simd);
  return opt;
}

// steady-gait snapshots made by simulate, by gait (model, dt, initial, snapshot settings), so
// that many runs of one gait walk to it once
struct SnapshotCache {
  std::mutex mu;
  std::map<std::string, reinit::Snapshot> by_key;
  size_t made = 0;

  const reinit::Snapshot* get(const reinit::Scenario& sc) {
    if (sc.start != reinit::StartKind::snapshot || !sc.snapshot.file.empty()) return nullptr;  // a file: read each time
    const std::string key = Json{{"model", reinit::to_json(sc.model)}, {"dt", sc.dt}, {"initial", reinit::to_json(sc.initial)},
                                 {"snapshot", reinit::to_json(sc.snapshot)}}
                                .dump();
    std::lock_guard<std::mutex> lock(mu);
    auto it = by_key.find(key);
    if (it != by_key.end()) return &it->second;
    if (by_key.size() >= 256) by_key.clear();
    const reinit::Snapshot s = reinit::cli::start_snapshot(reinit::make_model(sc.model), sc);
    ++made;
    return &by_key.emplace(key, s).first->second;
  }
};
SnapshotCache g_snapshots;

std::string name_of(const py::object& config) {
  return py::isinstance<py::str>(config) ? config.cast<std::string>() : std::string("<dict>");
}

py::tuple simulate(const py::object& config, const py::dict& sets, bool trajectory, bool bsps, bool reuse_snapshot) {
  const Json doc = config_document(config, sets);
  const std::string name = name_of(config);
  reinit::Trajectory tr;
  Json out;
  {
    py::gil_scoped_release nogil;
    const reinit::Scenario sc = reinit::scenario_from_json(doc);
    const reinit::Snapshot* snap = reuse_snapshot ? g_snapshots.get(sc) : nullptr;
    out = reinit::cli::simulate_document(sc, name, bsps, trajectory ? &tr : nullptr, snap);
  }
  py::object traj = py::none();
  if (trajectory) {
    // one copy: the rows into one (rows x columns) array; the package's columns are views of it
    const size_t n = tr.rows.size(), m = tr.columns.size();
    py::array_t<double> a({n, m});
    auto w = a.mutable_unchecked<2>();
    for (size_t i = 0; i < n; ++i)
      for (size_t k = 0; k < m; ++k) w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = tr.rows[i][k];
    traj = py::make_tuple(py::cast(tr.columns), a);
  }
  return py::make_tuple(to_python(out), traj);
}

py::object snapshot(const py::object& config, const py::dict& sets, bool stability, bool dt_check) {
  const Json doc = config_document(config, sets);
  if (dt_check && !stability) throw reinit::ConfigError("dt_check", "checks the stability: give stability=True too");
  Json out;
  {
    py::gil_scoped_release nogil;
    out = reinit::cli::snapshot_document(reinit::scenario_from_json(doc), stability, nullptr, nullptr, dt_check);
  }
  return to_python(out);
}

// a batch command's document: run(opt) under the stop signals with progress through the
// callback; KeyboardInterrupt (the journal kept) when stopped
template <class Run>
py::object batch_document(reinit::SweepOptions opt, const py::object& progress, const Run& run) {
  PyProgress pr(progress);
  opt.progress = pr.callback();
  const reinit::cli::Documented d = run_stoppable(pr, [&](const std::atomic<bool>* stop) {
    opt.stop = stop;
    return run(opt);
  });
  if (d.interrupted) raise_interrupt(opt.journal_path);
  return to_python(d.doc);
}

py::object sweep(const py::object& config, const py::dict& sets, int threads, const std::string& engine,
                 const std::string& simd, const std::string& shard, const std::string& journal, bool no_prefix,
                 bool no_adaptive, const py::object& progress) {
  const reinit::AdaptiveSweep s = reinit::adaptive_sweep_from_json(config_document(config, sets), no_adaptive);
  return batch_document(batch_options(threads, engine, simd, shard, journal, no_prefix), progress,
                        [&](const reinit::SweepOptions& o) { return reinit::cli::sweep_document(s, name_of(config), o); });
}

py::object critical(const py::object& config, const py::dict& sets, int threads, const std::string& engine,
                    const std::string& simd, const std::string& shard, const std::string& journal, bool no_prefix,
                    bool dt_check, const py::object& progress) {
  const Json doc = config_document(config, sets);
  const reinit::CriticalConfig cfg = reinit::critical_from_json(doc);
  if (dt_check && !shard.empty()) throw reinit::ConfigError("dt_check", "checks a whole curve: run it without shard");
  return batch_document(batch_options(threads, engine, simd, shard, journal, no_prefix), progress,
                        [&](const reinit::SweepOptions& o) {
                          reinit::cli::Documented d = reinit::cli::critical_document(cfg, name_of(config), o);
                          if (dt_check && !d.interrupted) {
                            const reinit::cli::Documented c = reinit::cli::critical_dt_check(doc, d.doc, o);
                            if (c.interrupted) return c;
                            d.doc = c.doc;
                          }
                          return d;
                        });
}

py::object shock(const py::object& config, const py::dict& sets, int threads, const std::string& engine,
                 const std::string& simd, const std::string& shard, const std::string& journal, bool no_prefix,
                 const py::object& progress) {
  const reinit::ShockConfig cfg = reinit::shock_from_json(config_document(config, sets));
  return batch_document(batch_options(threads, engine, simd, shard, journal, no_prefix), progress,
                        [&](const reinit::SweepOptions& o) { return reinit::cli::shock_document(cfg, name_of(config), o); });
}

py::object mfpt(const py::object& config, const py::dict& sets, int threads, const std::string& engine,
                const std::string& simd, const std::string& shard, const std::string& journal, const py::object& progress) {
  const reinit::MfptConfig cfg = reinit::mfpt_from_json(config_document(config, sets));
  return batch_document(batch_options(threads, engine, simd, shard, journal, false), progress,
                        [&](const reinit::SweepOptions& o) { return reinit::cli::mfpt_document(cfg, name_of(config), o); });
}

py::tuple optimize(const py::object& config, const py::dict& sets, int threads, const std::string& engine,
                   const std::string& simd, const py::object& progress) {
  const Json doc = config_document(config, sets);
  const reinit::RunEngine e{reinit::cli::engine_from_options(engine, simd), 0};
  const int n = reinit::cli::thread_count(threads);
  PyProgress pr(progress);
  const reinit::cli::Optimized o = run_stoppable(pr, [&](const std::atomic<bool>* stop) {
    return reinit::cli::optimize_document(doc, name_of(config), n, e, stop, false, pr.callback());
  });
  if (o.interrupted) raise_interrupt("");
  return py::make_tuple(to_python(o.doc), to_python(o.found), o.error);
}

py::object branch(const py::object& config, const py::dict& sets, const std::string& param, double from, double to,
                  int steps, const std::string& journal, double duration, const py::object& critical_phase,
                  double critical_max, double critical_tolerance, double critical_duration, const py::object& progress) {
  const reinit::Scenario base = reinit::scenario_from_json(config_document(config, sets));
  reinit::BranchSpec s;
  s.param = reinit::parse_field_path(param, "param");
  s.from = from, s.to = to, s.steps = steps;
  s.summary_duration = duration;
  s.critical = !critical_phase.is_none();
  if (s.critical) s.critical_phase = critical_phase.cast<double>();
  s.critical_max = critical_max, s.critical_tolerance = critical_tolerance, s.critical_duration = critical_duration;
  reinit::check_branch_spec(base, s);
  PyProgress pr(progress);
  const auto cb = pr.callback();
  const reinit::cli::Documented d = run_stoppable(pr, [&](const std::atomic<bool>* stop) {
    return reinit::cli::branch_document(base, s, name_of(config), journal, stop, [&cb](size_t done, size_t total, const Json&) {
      if (cb) cb(done, total);
    });
  });
  if (d.interrupted) raise_interrupt(journal);
  return to_python(d.doc);
}

py::object policy_fit(const py::object& map) {
  const Json doc = py::isinstance<py::str>(map) ? reinit::read_result_file(map.cast<std::string>())
                                                : to_json_value(map, "", 0);
  Json p;
  {
    py::gil_scoped_release nogil;
    p = reinit::cli::policy_fit_document(doc, name_of(map));
  }
  return to_python(p);
}

py::list fields() {
  py::list out;
  for (const reinit::FieldDoc& f : reinit::scenario_fields()) {
    py::dict d;
    d["path"] = f.path, d["unit"] = f.unit, d["default"] = f.default_text, d["range"] = f.range_text;
    d["description"] = f.description;
    out.append(d);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "reinit's C++ engine in-process (use the reinit package, not this module)";
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::object err = py::handle(config_error.ptr())(py::str(e.what()));
      err.attr("path") = py::str(e.path());
      PyErr_SetObject(config_error.ptr(), err.ptr());
    } catch (const reinit::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  m.def("version", [] { return std::string(reinit::version()); });
  m.def("git_commit", [] { return std::string(reinit::git_commit()); });
  m.def("simd", [] { return std::string(reinit::simd_target()); });
  m.def("defaults", [] { return to_python(reinit::to_json(reinit::Scenario{})); });
  m.def("fields", &fields);
  m.def("fields_markdown", &reinit::fields_markdown);
  m.def("read_json", [](const std::string& path) { return to_python(reinit::read_result_file(path)); });
  m.def("write_map", [](const py::object& map, const std::string& path, const std::string& format) {
    const Json doc = to_json_value(map, "", 0);
    if (!doc.is_object() || doc.value("format", Json()) != Json("reinit-survival-map"))
      throw reinit::ConfigError("map", "not a reinit survival map (a sweep's or load's map)");
    py::gil_scoped_release nogil;
    reinit::cli::write_map_file(path, doc, reinit::map_format(format, path, "format"));
  });
  m.def("config", [](const py::object& c, const py::dict& sets) { return to_python(config_document(c, sets)); });
  m.def("scenario", [](const py::object& c, const py::dict& sets) {
    return to_python(reinit::to_json(reinit::scenario_from_json(config_document(c, sets))));
  });
  m.def("snapshots_made", [] { return g_snapshots.made; });
  m.def("simulate", &simulate);
  m.def("snapshot", &snapshot);
  m.def("sweep", &sweep);
  m.def("critical", &critical);
  m.def("shock", &shock);
  m.def("mfpt", &mfpt);
  m.def("optimize", &optimize);
  m.def("branch", &branch);
  m.def("policy_fit", &policy_fit);
}
