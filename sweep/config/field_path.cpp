#include "sweep/config/field_path.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "core/io/config_io.h"

namespace reinit {

namespace {

// what a visit found at the path
struct Found {
  bool numeric = false;  // a number sits at the path
  std::string unit;
};

// walks visit_fields along the path's tokens from `pos`; at the leaf, applies `at` (a numeric
// leaf: a real or an integer) and records what it found
template <class At>
class Walk {
 public:
  Walk(const FieldPath& p, size_t pos, std::string parent, At& at, Found& found)
      : p_(p), pos_(pos), parent_(std::move(parent)), at_(at), found_(found) {}

  void num(const char* name, double& v, const char* unit, Range r) {
    if (!leaf(name)) return;
    note(true, unit);
    at_.real(parent_, name, v, unit, r);
  }
  void integer(const char* name, int& v, int lo, int hi) {
    if (!leaf(name)) return;
    note(true, "1");
    at_.whole(parent_, name, v, lo, hi);
  }
  void flag(const char* name, bool&) { if (leaf(name)) note(false, ""); }
  void text(const char* name, std::string&) { if (leaf(name)) note(false, ""); }
  template <class E>
  void choice(const char* name, E&, std::initializer_list<std::pair<const char*, E>>) {
    if (leaf(name)) note(false, "");
  }
  template <class T>
  void object(const char* name, T& sub) {
    if (!inner(name)) return;
    Walk w(p_, pos_ + 1, child(name), at_, found_);
    visit_fields(sub, w);
  }
  template <class T>
  void list(const char* name, std::vector<T>& items) {
    if (!inner(name) || !index_follows() || p_.tokens[pos_ + 1].index >= items.size()) return;
    const size_t i = p_.tokens[pos_ + 1].index;
    if (pos_ + 2 == p_.tokens.size()) return note(false, "");  // a whole item is no number
    Walk w(p_, pos_ + 2, child(name) + "[" + std::to_string(i) + "]", at_, found_);
    visit_fields(items[i], w);
  }
  void numbers(const char* name, std::vector<double>& v, const char* unit, Range r) {
    if (leaf(name)) return note(false, "");  // the whole list
    if (!inner(name) || !index_follows() || pos_ + 2 != p_.tokens.size()) return;
    const size_t i = p_.tokens[pos_ + 1].index;
    if (i >= v.size() && !p_.is_schedule()) return;  // past the end of a fixed list: no field
    note(true, unit);
    at_.entry(parent_, name, v, i, unit, r);
  }

 private:
  bool leaf(const char* name) const { return pos_ + 1 == p_.tokens.size() && p_.tokens[pos_].key == name; }
  bool inner(const char* name) const { return pos_ + 1 < p_.tokens.size() && p_.tokens[pos_].key == name; }
  bool index_follows() const { return p_.tokens[pos_ + 1].key.empty(); }
  void note(bool numeric, const char* unit) {
    found_.numeric = numeric;
    found_.unit = unit;
  }
  std::string child(const char* name) const { return parent_.empty() ? std::string(name) : parent_ + "." + name; }

  const FieldPath& p_;
  size_t pos_;
  std::string parent_;
  At& at_;
  Found& found_;
};

// finds only
struct Look {
  void real(const std::string&, const char*, double&, const char*, Range) {}
  void whole(const std::string&, const char*, int&, int, int) {}
  void entry(const std::string&, const char*, std::vector<double>&, size_t, const char*, Range) {}
};

// sets the value, after the reader's checks when `check`; a schedule entry past the end grows
// the list with `fill`
struct Assign {
  double value;
  double fill;
  bool check;
  void real(const std::string& parent, const char* name, double& v, const char* unit, Range r) {
    if (check) {
      const Json one = {{name, value}};
      JsonReader(one, parent).num(name, v, unit, r);
    }
    v = value;
  }
  void whole(const std::string& parent, const char* name, int& v, int lo, int hi) {
    if (check) {
      const bool whole_number = std::fabs(value) < 9e15 && std::nearbyint(value) == value;
      const Json one = {{name, whole_number ? Json(static_cast<long long>(value)) : Json(value)}};
      JsonReader(one, parent).integer(name, v, lo, hi);
    }
    v = static_cast<int>(value);
  }
  void entry(const std::string& parent, const char* name, std::vector<double>& v, size_t i, const char* unit,
             Range r) {
    if (i >= v.size()) v.resize(i + 1, fill);
    if (check) {
      std::vector<double> with = v;
      with[i] = value;
      const Json one = {{name, with}};
      JsonReader(one, parent).numbers(name, with, unit, r);
    }
    v[i] = value;
  }
};

template <class At>
Found walk(Scenario& sc, const FieldPath& p, At& at) {
  Found f;
  Walk<At> w(p, 0, "", at, f);
  visit_fields(sc, w);
  return f;
}

}  // namespace

bool FieldPath::is_schedule() const {
  return tokens.size() == 3 && tokens[0].key == "phi_c_schedule" && tokens[1].key == "values" &&
         tokens[2].key.empty();
}

FieldPath parse_field_path(const std::string& path, const std::string& where) {
  FieldPath out;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1)
        throw ConfigError(where, "malformed path '" + path + "'");
      const std::string num = path.substr(i + 1, close - i - 1);
      for (char c : num)
        if (c < '0' || c > '9') throw ConfigError(where, "malformed index in path '" + path + "'");
      // a schedule or push list longer than this is no scenario anyone runs
      if (num.size() > 5 || std::stoul(num) > 10000)
        throw ConfigError(where, "index " + num + " in path '" + path + "' is above 10000");
      out.tokens.push_back(FieldPath::Token{"", std::stoul(num)});
      i = close + 1;
      continue;
    }
    size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    out.tokens.push_back(FieldPath::Token{path.substr(i, j - i), 0});
    i = j;
  }
  if (out.tokens.empty()) throw ConfigError(where, "empty path");
  for (const FieldPath::Token& k : out.tokens) {
    if (!k.key.empty()) out.text += (out.text.empty() ? "" : ".") + k.key;
    else out.text += "[" + std::to_string(k.index) + "]";
  }
  return out;
}

FieldInfo find_field(const Scenario& sc, const FieldPath& p) {
  Scenario copy = sc;  // visit_fields takes a mutable scenario; Look changes nothing
  Look look;
  const Found f = walk(copy, p, look);
  return FieldInfo{f.numeric, f.unit};
}

void set_field(Scenario& sc, const FieldPath& p, double value, Check check) {
  Assign a{value, sc.model.posture.phi_c_normal, check == Check::as_reader};
  const Found f = walk(sc, p, a);
  if (!f.numeric) throw ConfigError(p.text, "no numeric field at this path ('reinit defaults' lists them)");
}

}  // namespace reinit
