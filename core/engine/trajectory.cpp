#include "core/engine/trajectory.h"

#include <cstdio>
#include <sstream>

#include "core/io/config_io.h"

namespace reinit {

namespace {

// what one row's getter sees
struct RowInput {
  const State& x;
  const Terms& tm;
  const Discrete& d;
  const Ankle& al;
  const Ankle& ar;
  double t;
  double x0;  // the run's own start: horizontal positions count from x1 = 0 there [m]
};

struct Column {
  const char* name;
  double (*get)(const RowInput&);
};

template <int I>
double state_at(const RowInput& r) {
  return r.x[I];
}

// the trajectory's columns, in order: the one list of names and what each holds
const Column kColumns[] = {
    {"t", [](const RowInput& r) { return r.t; }},
    {"x1", [](const RowInput& r) { return r.x[ix::x1] - r.x0; }}, {"x2", state_at<1>}, {"x3", state_at<2>},
    {"x4", state_at<3>}, {"x5", state_at<4>}, {"x6", state_at<5>},
    {"xd1", state_at<6>}, {"xd2", state_at<7>}, {"xd3", state_at<8>},
    {"xd4", state_at<9>}, {"xd5", state_at<10>}, {"xd6", state_at<11>},
    {"knee_l", [](const RowInput& r) { return knee_angle(r.x, kLeft); }},
    {"knee_r", [](const RowInput& r) { return knee_angle(r.x, kRight); }},
    {"ankle_lx", [](const RowInput& r) { return r.al.x - r.x0; }},
    {"ankle_ly", [](const RowInput& r) { return r.al.y; }},
    {"ankle_rx", [](const RowInput& r) { return r.ar.x - r.x0; }},
    {"ankle_ry", [](const RowInput& r) { return r.ar.y; }},
    {"u_p1", [](const RowInput& r) { return r.x[ix::up1]; }},
    {"u_p2", [](const RowInput& r) { return r.x[ix::up2]; }},
    {"f_up1", [](const RowInput& r) { return relu(r.x[ix::up1]); }},
    {"f_up2", [](const RowInput& r) { return relu(r.x[ix::up2]); }},
    {"T_r1", [](const RowInput& r) { return r.tm.T_r[0]; }},
    {"T_r2", [](const RowInput& r) { return r.tm.T_r[1]; }},
    {"T_r3", [](const RowInput& r) { return r.tm.T_r[2]; }},
    {"T_r4", [](const RowInput& r) { return r.tm.T_r[3]; }},
    {"T_r5", [](const RowInput& r) { return r.tm.T_r[4]; }},
    {"T_r6", [](const RowInput& r) { return r.tm.T_r[5]; }},
    {"T_bsp_l", [](const RowInput& r) { return r.tm.T_bsp[0]; }},
    {"T_bsp_r", [](const RowInput& r) { return r.tm.T_bsp[1]; }},
    {"F_g1", [](const RowInput& r) { return r.tm.F_g[0]; }},
    {"F_g2", [](const RowInput& r) { return r.tm.F_g[1]; }},
    {"F_g3", [](const RowInput& r) { return r.tm.F_g[2]; }},
    {"F_g4", [](const RowInput& r) { return r.tm.F_g[3]; }},
    {"phi_c", [](const RowInput& r) { return r.d.phi_c; }},
    {"push", [](const RowInput& r) { return -r.d.push; }},  // positive backward, as configured
    {"contact_l", [](const RowInput& r) { return r.d.contact[kLeft] ? 1.0 : 0.0; }},
    {"contact_r", [](const RowInput& r) { return r.d.contact[kRight] ? 1.0 : 0.0; }},
};

}  // namespace

void Trajectory::reset() {
  columns.clear();
  for (const Column& c : kColumns) columns.emplace_back(c.name);
  rows.clear();
}

void Trajectory::record(const Walker& w, double t, const Terms& tm, const Discrete& d) {
  const State& x = w.state();
  const Ankle al = ankle(w.model(), x, kLeft), ar = ankle(w.model(), x, kRight);
  const RowInput in{x, tm, d, al, ar, t, w.x1_start()};
  std::vector<double> r;
  r.reserve(std::size(kColumns));
  for (const Column& c : kColumns) r.push_back(c.get(in));
  rows.push_back(std::move(r));
}

std::string Trajectory::to_csv() const {
  std::ostringstream o;
  for (size_t i = 0; i < columns.size(); ++i) o << (i ? "," : "") << columns[i];
  o << "\n";
  char buf[32];
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", r[i]);
      o << (i ? "," : "") << buf;
    }
    o << "\n";
  }
  return o.str();
}

std::string Trajectory::to_json() const {
  Json j;
  j["columns"] = columns;
  Json data = Json::array();
  for (const auto& r : rows) data.push_back(r);
  j["rows"] = std::move(data);
  return j.dump() + "\n";
}

}  // namespace reinit
