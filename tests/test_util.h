// Shared helpers of the test suite.
#pragma once

#include <string>

#include "core/config_io.h"
#include "core/report.h"

namespace reinit::test {

inline std::string source_path(const std::string& rel) { return std::string(REINIT_SOURCE_DIR) + "/" + rel; }

// ../shared/reference beside the checkout, as laid out for developers and CI
inline std::string reference_path(const std::string& name) {
  return std::string(REINIT_SOURCE_DIR) + "/../shared/reference/" + name;
}

// a model with ground, damping and every torque off: a free 5-link chain under gravity
inline ModelParams conservative_params() {
  ModelParams p;
  p.ground.k_g = p.ground.b_g = 0;
  JointParams& j = p.joints;
  j.k_r = j.b_r = j.b = 0;
  j.p1 = j.p2 = j.p3 = j.p4 = j.p5 = j.p6 = 0;
  j.p_e1 = j.p_v1 = j.p_e2 = j.p_v2 = 0;
  p.posture.enabled = false;
  return p;
}

}  // namespace reinit::test
