#include "core/io/config_io.h"

#include <cstdint>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace reinit {

std::string json_type_name(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "object";
    case Json::value_t::array: return "array";
    case Json::value_t::string: return "string";
    case Json::value_t::boolean: return "boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "number";
    default: return "value";
  }
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string format_number(double v) {
  if (v == kInf) return "inf";
  if (v == -kInf) return "-inf";
  char buf[64];
  if (v == std::floor(v) && std::fabs(v) < 1e6) {  // whole numbers in full: 10, not 1e+01
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // prefer the shortest form that round-trips
  for (int p = 1; p <= 17; ++p) {
    char b2[64];
    std::snprintf(b2, sizeof b2, "%.*g", p, v);
    if (std::strtod(b2, nullptr) == v) return b2;
  }
  return buf;
}

bool integer_in(const Json& e, long long lo, long long hi, long long& out) {
  if (e.is_number_unsigned()) {
    const unsigned long long u = e.get<unsigned long long>();
    if (hi < 0 || u > static_cast<unsigned long long>(hi)) return false;
    out = static_cast<long long>(u);
  } else if (e.is_number_integer()) {
    out = e.get<long long>();
  } else {
    return false;
  }
  return out >= lo && out <= hi;
}

}  // namespace reinit
