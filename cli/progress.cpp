#include "cli/progress.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include <unistd.h>

namespace reinit::cli {

std::string fmt_duration(double s) {
  char b[32];
  if (!(s >= 0) || !std::isfinite(s)) return "?";
  if (s > 1e7) {
    std::snprintf(b, sizeof b, "%.3g days", s / 86400);
    return b;
  }
  if (s < 90) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 5400) std::snprintf(b, sizeof b, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(b, sizeof b, "%.0fh%02.0fm", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
  return b;
}

Progress::Progress(std::string unit, std::string tag)
    : unit_(std::move(unit)), tag_(std::move(tag)), tty_(::isatty(2) != 0), t0_(now()) {}

double Progress::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Progress::stage(const std::string& label) {
  label_ = label;
  first_ = true;
  t0_ = now();
  last_ = -1e9;
}

void Progress::end() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

void Progress::operator()(size_t done, size_t total) {
  const double t = now() - t0_;
  if (first_) {
    first_ = false;
    start_done_ = done;
  }
  const bool end = done == total;
  if (!end && t - last_ < (tty_ ? 0.2 : 10.0)) return;
  last_ = t;
  const double rate = t > 0 ? static_cast<double>(done - start_done_) / t : 0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : -1;
  const char* u = unit_.c_str();
  if (tty_) {
    const int width = 30;
    const int fill = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r%s[%.*s%*s] %zu/%zu %s  %.1f %s/s  ETA %s   ", label_.c_str(), fill,
                 "##############################", width - fill, "", done, total, u, rate, u, fmt_duration(eta).c_str());
    open_ = !end;
    if (end) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "%s: %s%zu/%zu %s, %.1f %s/s, ETA %s\n", tag_.c_str(), label_.c_str(), done, total, u, rate, u,
                 fmt_duration(eta).c_str());
  }
}

}  // namespace reinit::cli
