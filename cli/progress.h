// Progress of a long command on stderr: a bar with done/total, rate and ETA on a terminal, a
// plain line every 10 s otherwise (logs, Slurm). A stage (an adaptive map's level) restarts the
// rate and the ETA.
#pragma once

#include <cstddef>
#include <string>

namespace reinit::cli {

std::string fmt_duration(double seconds);  // "42s", "3m05s", "2h10m", "694 days"; "?" when unknown

class Progress {
 public:
  // unit counts what is done ("cells", "points"); tag starts the plain lines ("sweep")
  explicit Progress(std::string unit = "cells", std::string tag = "sweep");
  void operator()(size_t done, size_t total);
  void stage(const std::string& label);  // e.g. "level 2/5: "; rate and ETA start over
  void end();  // ends the terminal line when the work stopped before total (a search that converged)

 private:
  static double now();
  std::string unit_, tag_, label_;
  bool tty_, first_ = true, open_ = false;
  double t0_, last_ = -1e9;
  size_t start_done_ = 0;
};

}  // namespace reinit::cli
