// The file form of a steady-gait snapshot: everything a run needs to continue the gait exactly
// (state, discrete state, touchdowns, pending posture-neuron onsets), with the model and dt it
// was made with, so that a scenario can start from a file instead of walking to the gait again.
#pragma once

#include <string>

#include "core/engine/walker.h"
#include "core/io/config_io.h"
#include "core/model/model.h"

namespace reinit {

// the snapshot with the model it belongs to (the "snapshot" block of `reinit snapshot`)
Json snapshot_to_json(const Snapshot& s, const ModelParams& model);

// the snapshot of a "snapshot" block (snapshot_to_json), with dt; ConfigError or Json::exception
// for an incomplete block (the model is not checked)
Snapshot snapshot_from_json(const Json& j, double dt);

// a snapshot file written by `reinit snapshot -o`; ConfigError naming snapshot.file when it is
// not one, or was made with another model or dt (naming the first field that differs)
Snapshot load_snapshot_file(const std::string& path, const Model& m, double dt, const std::string& checksum = "");

}  // namespace reinit
