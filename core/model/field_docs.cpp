#include "core/model/field_docs.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <utility>

#include "core/io/config_io.h"
#include "core/model/scenario.h"
#include "core/model/state_names.h"

namespace reinit {

namespace {

// exponents without "+" and leading zeros: 1e9, 1e-7
std::string short_exponent(std::string s) {
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  size_t k = e + 1;
  const bool minus = k < s.size() && s[k] == '-';
  if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
  while (k + 1 < s.size() && s[k] == '0') ++k;
  return s.substr(0, e + 1) + (minus ? "-" : "") + s.substr(k);
}

// for reading: simple multiples of pi as such ("0.11π"), the rest as format_number gives it
std::string doc_number(double v) {
  if (std::isfinite(v) && v != std::floor(v)) {
    const std::string pi = format_number(v / kPi);
    if (pi.size() <= 4 && std::strtod(pi.c_str(), nullptr) * kPi == v) return (pi == "1" ? "" : pi == "-1" ? "-" : pi) + "π";
  }
  return short_exponent(format_number(v));
}

// an infinite end is open: every value is finite
std::string range_of(const Range& r) {
  if (std::isinf(r.lo) && std::isinf(r.hi)) return "any finite number";
  return std::string(r.lo_open || std::isinf(r.lo) ? "(" : "[") + doc_number(r.lo) + ", " + doc_number(r.hi) +
         (r.hi_open || std::isinf(r.hi) ? ")" : "]");
}

// a visit_fields visitor that records each field instead of reading or writing it
class DocWalker {
 public:
  explicit DocWalker(std::vector<FieldDoc>& out, std::string path = "") : out_(out), path_(std::move(path)) {}

  void num(const char* name, double& v, const char* unit, Range r) { add(name, unit, doc_number(v), range_of(r)); }
  void integer(const char* name, int& v, int lo, int hi) {
    add(name, "1", std::to_string(v), "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void flag(const char* name, bool& v) { add(name, "", v ? "true" : "false", "true or false"); }
  void text(const char* name, std::string& v) { add(name, "", Json(v).dump(), "text"); }
  template <class E>
  void choice(const char* name, E& v, std::initializer_list<std::pair<const char*, E>> opts) {
    std::string names, def;
    for (const auto& o : opts) {
      names += std::string(names.empty() ? "" : ", ") + o.first;
      if (o.second == v) def = o.first;
    }
    add(name, "", def, "one of: " + names);
  }
  template <class T>
  void object(const char* name, T& sub) {
    DocWalker w(out_, child(name));
    visit_fields(sub, w);
  }
  // a list: its default length, then the fields of one element as "name[].field"
  template <class T>
  void list(const char* name, std::vector<T>& items) {
    add(name, "", items.empty() ? "[]" : std::to_string(items.size()) + " entries", "list");
    T item{};
    DocWalker w(out_, child(name) + "[]");
    visit_fields(item, w);
  }
  void numbers(const char* name, std::vector<double>& v, const char* unit, Range r) {
    std::string def;
    for (double x : v) def += (def.empty() ? "" : ", ") + doc_number(x);
    add(name, unit, "[" + def + "]", "list of numbers in " + range_of(r));
  }

 private:
  std::string child(const char* name) const { return path_.empty() ? std::string(name) : path_ + "." + name; }
  void add(const char* name, const char* unit, std::string def, std::string range) {
    const std::string p = child(name);
    out_.push_back(FieldDoc{p, unit, std::move(def), std::move(range), field_description(p)});
  }
  std::vector<FieldDoc>& out_;
  std::string path_;
};

}  // namespace

std::vector<FieldDoc> scenario_fields() {
  std::vector<FieldDoc> out;
  Scenario s;
  DocWalker w(out);
  visit_fields(s, w);
  return out;
}

namespace {

// a field of a state vector (a perturbation's delta, direction, scale): "parent." and its
// coordinate's index, or -1
int state_field(const std::string& path, std::string& parent) {
  const size_t dot = path.rfind('.');
  const bool perturb = path.rfind("perturb[].", 0) == 0, kick = path.rfind("push_process.kick.", 0) == 0;
  if (dot == std::string::npos || (!perturb && !kick)) return -1;
  parent = path.substr(0, dot + 1);
  return parent == "perturb[]." || parent == "push_process.kick." ? -1 : state_index(path.substr(dot + 1));
}

}  // namespace

// a state vector's 40 fields as one row (their defaults and ranges are alike; their units are
// the coordinates')
std::string fields_markdown() {
  std::string t = "| field | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const FieldDoc& f : scenario_fields()) {
    std::string parent;
    const int i = state_field(f.path, parent);
    if (i > 0) continue;
    if (i == 0) {
      const std::string what = f.description.substr(0, f.description.size() - std::strlen(kStateCoordinates[0].meaning));
      t += "| `" + parent + "NAME` | " + f.default_text + " | NAME's | " + f.range_text + " | " + what +
           "coordinate NAME: x1..x6, xd1..xd6, u1..u12, v1..v12, u_p1, v_p1, u_p2, v_p2 |\n";
      continue;
    }
    t += "| `" + f.path + "` | " + f.default_text + " | " + (f.unit.empty() ? "" : f.unit) + " | " + f.range_text +
         " | " + f.description + " |\n";
  }
  return t;
}

}  // namespace reinit
