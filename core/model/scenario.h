// A scenario: the model, how to start, the pushes, the phi_c schedule and when to stop.
#pragma once

#include <string>
#include <vector>

#include "core/model/params.h"
#include "core/model/phi_policy.h"
#include "core/model/push_process.h"
#include "core/model/state.h"
#include "core/model/state_names.h"

namespace reinit {

// when a push starts: an absolute time, or a delay after the index-th BSP of a leg
// (BSPs counted from 0 at the start of the run); the delay is `delay` plus `phase` steady-gait
// step periods (a step is half the snapshot's stride period)
enum class OnsetRef { time, left_bsp, right_bsp, any_bsp };
struct Onset {
  OnsetRef after = OnsetRef::left_bsp;
  int index = 0;       // which BSP of that kind (0 = first after the start) [1]
  double delay = 0.0;  // delay after that BSP [s]
  double phase = 0.0;  // further delay as a fraction of the steady gait's step period [1]
  double time = 0.0;   // absolute onset for after = "time" [s]
};

struct Push {
  double force = 0.0;     // peak magnitude; positive pushes backward (enters q1 as -F) [N]
  double duration = 0.1;  // [s]
  PushShape shape = PushShape::square;
  Onset onset;
};

// a state perturbation (docs/perturbations.md): at its onset (as a push's: a time, or a delay or
// phase after a BSP) the state jumps by delta + size * u, u_i = scale_i d_i / |d| for the
// direction d; |d| is its Euclidean length, so u has length 1 in the norm
// ||e||_scale = sqrt(sum_i (e_i / scale_i)^2) and `size` is the jump's length in that norm
struct Perturbation {
  Onset onset;
  StateVector delta;      // added as given
  StateVector direction;  // with `size`: a jump of that length along it
  double size = 0.0;      // [1: in the scale's norm]
  StateScale scale;
};

// phi_c[j] is the knee target during the approach to the j-th BSP counted from the reference:
// "push": BSP 0 is the first BSP after the onset of pushes[push], and phi_c[0] is set at that
// onset; "start": BSP 0 is the first BSP of the run. Later BSPs use phi_c_normal.
enum class ScheduleRef { push, start };
struct PhiSchedule {
  ScheduleRef reference = ScheduleRef::push;
  int push = 0;                // which push the schedule is relative to [1]
  std::vector<double> values;  // phi_c per BSP [rad]
};

enum class StartKind { snapshot, initial };
struct SnapshotParams {
  // a snapshot written by `reinit snapshot -o FILE` (path relative to the working directory):
  // the run starts from it instead of walking to the steady gait, once it is checked to be of
  // this model and dt; the other snapshot fields then do not apply
  std::string file;
  // FNV-1a of the file's JSON (16 hex digits): filled in from the file when the config is read
  // (so the config echo, and with it the config hash, names the file's content, not only its
  // path), or given to pin a file: a file whose content differs is refused
  std::string file_checksum;
  // the section residual has an O(dt) floor from step-granular events (docs/model.md):
  // about 0.02 median, 0.07 max at dt = 5e-4, so the default accepts any stride near it
  double tolerance = 0.05;  // Poincare residual (max-norm, left-BSP section) to accept [1]
  int min_strides = 20;     // left BSPs before the residual is tested [1]
  int max_strides = 200;    // give up after this many left BSPs [1]
  // continuation start: from the default model's steady gait, move every numeric model
  // parameter linearly to this scenario's over ramp_time, then settle (docs/model.md)
  bool continuation = false;
  double ramp_time = 10.0;  // [s]
};

struct StopParams {
  double duration = 30.0;       // longest simulated time [s]
  int horizon = -1;             // stop as walking this many BSPs after the last push ends (-1: off) [1]
  bool stop_on_recovery = false;  // stop as walking once the gait is back at the snapshot
  bool stop_on_fall = true;       // end the run at a fall (false: integrate on to duration)
  double recovery_tolerance = 0.15;  // section distance to the snapshot that counts as recovered [1]
  int recovery_strides = 2;  // successive left BSPs within the tolerance to count as recovered [1]
};

// what a trajectory keeps; where it goes (and its format) only the command line says
// (`reinit simulate -t FILE.csv|.json`): a config never chooses a path to write
struct OutputParams {
  int every = 10;  // keep every n-th step [1]
};

struct Scenario {
  ModelParams model;
  double dt = 5e-4;  // RK4 step [s]
  StartKind start = StartKind::snapshot;
  StartParams initial;
  SnapshotParams snapshot;
  std::vector<Push> pushes;
  std::vector<Perturbation> perturb;
  PhiSchedule phi_c_schedule;
  PushProcess push_process;
  PhiPolicy phi_c_policy;
  StopParams stop;
  OutputParams output;
};

template <class V> void visit_fields(Onset& o, V& v) {
  v.choice("after", o.after,
           {{"time", OnsetRef::time}, {"left_bsp", OnsetRef::left_bsp},
            {"right_bsp", OnsetRef::right_bsp}, {"any_bsp", OnsetRef::any_bsp}});
  v.integer("index", o.index, 0, 100000);
  v.num("delay", o.delay, "s", Range{0.0, 100.0});
  v.num("phase", o.phase, "1", Range{0.0, 100.0});
  v.num("time", o.time, "s", Range{0.0, 1e6});
}

template <class V> void visit_fields(Push& p, V& v) {
  v.num("force", p.force, "N", Range{-1e5, 1e5});
  v.num("duration", p.duration, "s", Range{0.0, 100.0, true, false});
  v.choice("shape", p.shape, {{"square", PushShape::square}, {"half_sine", PushShape::half_sine}});
  v.object("onset", p.onset);
}

template <class V> void visit_fields(Perturbation& p, V& v) {
  v.object("onset", p.onset);
  v.object("delta", p.delta);
  v.object("direction", p.direction);
  v.num("size", p.size, "1", Range{-1e3, 1e3});
  v.object("scale", p.scale);
}

template <class V> void visit_fields(PhiSchedule& s, V& v) {
  v.choice("reference", s.reference, {{"push", ScheduleRef::push}, {"start", ScheduleRef::start}});
  v.integer("push", s.push, 0, 100000);
  v.numbers("values", s.values, "rad", Range{-kPi / 2, kPi / 2});
}

template <class V> void visit_fields(SnapshotParams& s, V& v) {
  v.text("file", s.file);
  v.text("file_checksum", s.file_checksum);
  v.num("tolerance", s.tolerance, "1", kPositive);
  v.integer("min_strides", s.min_strides, 1, 100000);
  v.integer("max_strides", s.max_strides, 1, 100000);
  v.flag("continuation", s.continuation);
  v.num("ramp_time", s.ramp_time, "s", Range{0.0, 1e4});
}

template <class V> void visit_fields(StopParams& s, V& v) {
  v.num("duration", s.duration, "s", Range{0.0, 1e6, true, false});
  v.integer("horizon", s.horizon, -1, 100000);
  v.flag("stop_on_recovery", s.stop_on_recovery);
  v.flag("stop_on_fall", s.stop_on_fall);
  v.num("recovery_tolerance", s.recovery_tolerance, "1", kPositive);
  v.integer("recovery_strides", s.recovery_strides, 1, 1000);
}

template <class V> void visit_fields(OutputParams& o, V& v) {
  v.integer("every", o.every, 1, 100000000);
}

template <class V> void visit_fields(Scenario& s, V& v) {
  v.object("model", s.model);
  v.num("dt", s.dt, "s", Range{1e-7, 1e-2});
  v.choice("start", s.start, {{"snapshot", StartKind::snapshot}, {"initial", StartKind::initial}});
  v.object("initial", s.initial);
  v.object("snapshot", s.snapshot);
  v.list("pushes", s.pushes);
  v.list("perturb", s.perturb);
  v.object("phi_c_schedule", s.phi_c_schedule);
  v.object("push_process", s.push_process);
  v.object("phi_c_policy", s.phi_c_policy);
  v.object("stop", s.stop);
  v.object("output", s.output);
}

// cross-field checks after parsing (ConfigError naming the field)
void validate(const Scenario& s);
// snapshot.file_checksum filled in from the file's content (ConfigError naming snapshot.file
// when it cannot be read); nothing when no snapshot.file is set or a checksum is given (a pin,
// checked where the snapshot is loaded: load_snapshot_file). So a config read again (a resume,
// a shard) names the file's content in its echo and hash, while a document's echo (a merge, a
// policy fit) is read without the file. `where` prefixes the field in messages ("base.")
void pin_snapshot_file(Scenario& s, const std::string& where = "");
// the checksum pin_snapshot_file gives a snapshot file's document
std::string snapshot_file_checksum(const Json& doc);

// the jump a perturbation adds to the state: delta + size * u (above)
State perturbation_jump(const Perturbation& p);

}  // namespace reinit
