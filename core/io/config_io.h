// JSON <-> config structs through the structs' single field lists (visit_fields).
// JsonReader validates type, range and enum names and rejects unknown keys, naming the path
// (e.g. "model.joints.k_r"); JsonWriter writes every field, defaults included.
#pragma once

#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/io/error.h"
#include "core/io/file_io.h"
#include "core/io/range.h"

namespace reinit {

std::string json_type_name(const Json& j);
std::string format_number(double v);
// FNV-1a (64 bit) of text as 16 hex digits: the config hash, cell checksums, snapshot pins
std::string fnv1a_hex(const std::string& text);

// a JSON integer in [lo, hi] (unsigned values above the range of long long included); false
// for anything else: a float, a string, an out-of-range value
bool integer_in(const Json& e, long long lo, long long hi, long long& out);

class JsonReader {
 public:
  JsonReader(const Json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object())
      throw ConfigError(path_.empty() ? "(top level)" : path_,
                        "expected an object, got " + json_type_name(j_));
  }

  void num(const char* name, double& v, const char* unit, Range r) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_number()) fail(name, "expected a number [" + std::string(unit) + "], got " + describe(*e));
    const double x = e->get<double>();
    if (!r.contains(x)) fail(name, "value " + format_number(x) + " out of range " + range_text(r));
    v = x;
  }
  void integer(const char* name, int& v, int lo, int hi) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_number_integer()) fail(name, "expected an integer, got " + describe(*e));
    long long x = 0;
    if (!integer_in(*e, lo, hi, x))
      fail(name, "value " + e->dump() + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    v = static_cast<int>(x);
  }
  void flag(const char* name, bool& v) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_boolean()) fail(name, "expected true or false, got " + describe(*e));
    v = e->get<bool>();
  }
  void text(const char* name, std::string& v) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_string()) fail(name, "expected a string, got " + describe(*e));
    v = e->get<std::string>();
  }
  template <class E>
  void choice(const char* name, E& v, std::initializer_list<std::pair<const char*, E>> opts) {
    const Json* e = take(name);
    if (!e) return;
    std::string names;
    for (const auto& o : opts) names += std::string(names.empty() ? "" : ", ") + o.first;
    if (!e->is_string()) fail(name, "expected one of {" + names + "}, got " + describe(*e));
    const std::string s = e->get<std::string>();
    for (const auto& o : opts)
      if (s == o.first) {
        v = o.second;
        return;
      }
    fail(name, "unknown value '" + s + "' (expected one of {" + names + "})");
  }
  template <class T>
  void object(const char* name, T& sub) {
    const Json* e = take(name);
    if (!e) return;
    JsonReader r(*e, child(name));
    visit_fields(sub, r);
    r.finish();
  }
  template <class T>
  void list(const char* name, std::vector<T>& items) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_array()) fail(name, "expected an array, got " + describe(*e));
    items.clear();
    for (size_t i = 0; i < e->size(); ++i) {
      T item{};
      JsonReader r((*e)[i], child(name) + "[" + std::to_string(i) + "]");
      visit_fields(item, r);
      r.finish();
      items.push_back(std::move(item));
    }
  }
  void numbers(const char* name, std::vector<double>& v, const char* unit, Range r) {
    const Json* e = take(name);
    if (!e) return;
    if (!e->is_array()) fail(name, "expected an array of numbers [" + std::string(unit) + "], got " + describe(*e));
    v.clear();
    for (size_t i = 0; i < e->size(); ++i) {
      const Json& x = (*e)[i];
      const std::string p = std::string(name) + "[" + std::to_string(i) + "]";
      if (!x.is_number()) fail(p.c_str(), "expected a number [" + std::string(unit) + "], got " + describe(x));
      const double d = x.get<double>();
      if (!r.contains(d)) fail(p.c_str(), "value " + format_number(d) + " out of range " + range_text(r));
      v.push_back(d);
    }
  }
  // reject keys no field took; keys starting with '_' are comments
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key()) && it.key().rfind('_', 0) != 0)
        throw ConfigError(child(it.key().c_str()), "unknown key");
  }
  [[noreturn]] void fail(const char* name, const std::string& msg) const {
    throw ConfigError(child(name), msg);
  }
  std::string child(const char* name) const {
    return path_.empty() ? std::string(name) : path_ + "." + name;
  }

 private:
  const Json* take(const char* name) {
    seen_.insert(name);
    auto it = j_.find(name);
    return it == j_.end() ? nullptr : &*it;
  }
  static std::string describe(const Json& e) {
    std::string d = e.dump();
    if (d.size() > 40) d = d.substr(0, 37) + "...";
    return json_type_name(e) + " " + d;
  }
  static std::string range_text(const Range& r) {
    return std::string(r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  const Json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

// writes all fields; also records each numeric field's unit by path (for sweep axes)
class JsonWriter {
 public:
  explicit JsonWriter(std::string path = "", std::map<std::string, std::string>* units = nullptr)
      : path_(std::move(path)), units_(units), j_(Json::object()) {}

  void num(const char* name, double& v, const char* unit, Range) {
    j_[name] = v;
    if (units_) (*units_)[child(name)] = unit;
  }
  void integer(const char* name, int& v, int, int) {
    j_[name] = v;
    if (units_) (*units_)[child(name)] = "1";
  }
  void flag(const char* name, bool& v) { j_[name] = v; }
  void text(const char* name, std::string& v) { j_[name] = v; }
  template <class E>
  void choice(const char* name, E& v, std::initializer_list<std::pair<const char*, E>> opts) {
    for (const auto& o : opts)
      if (o.second == v) j_[name] = o.first;
  }
  template <class T>
  void object(const char* name, T& sub) {
    JsonWriter w(child(name), units_);
    visit_fields(sub, w);
    j_[name] = std::move(w.j_);
  }
  template <class T>
  void list(const char* name, std::vector<T>& items) {
    Json a = Json::array();
    for (size_t i = 0; i < items.size(); ++i) {
      JsonWriter w(child(name) + "[" + std::to_string(i) + "]", units_);
      visit_fields(items[i], w);
      a.push_back(std::move(w.j_));
    }
    j_[name] = std::move(a);
  }
  void numbers(const char* name, std::vector<double>& v, const char* unit, Range) {
    j_[name] = v;
    if (units_)
      for (size_t i = 0; i < v.size(); ++i) (*units_)[child(name) + "[" + std::to_string(i) + "]"] = unit;
  }
  Json take() { return std::move(j_); }

 private:
  std::string child(const char* name) const {
    return path_.empty() ? std::string(name) : path_ + "." + name;
  }
  std::string path_;
  std::map<std::string, std::string>* units_;
  Json j_;
};

template <class T>
T from_json(const Json& j, const std::string& path) {
  T v{};
  JsonReader r(j, path);
  visit_fields(v, r);
  r.finish();
  return v;
}

template <class T>
Json to_json(const T& v, std::map<std::string, std::string>* units = nullptr) {
  T copy = v;
  JsonWriter w("", units);
  visit_fields(copy, w);
  return w.take();
}

}  // namespace reinit
