// parse_json_strict: nlohmann's SAX parser (iterative, so deep input cannot overflow the
// stack) building the document itself, refusing deep nesting and duplicate keys.
#include <string>
#include <vector>

#include "core/io/error.h"
#include "core/io/file_io.h"

namespace reinit {

namespace {

class StrictBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  bool null() { return add(Json(nullptr)); }
  bool boolean(bool v) { return add(Json(v)); }
  bool number_integer(number_integer_t v) { return add(Json(v)); }
  bool number_unsigned(number_unsigned_t v) { return add(Json(v)); }
  bool number_float(number_float_t v, const string_t&) { return add(Json(v)); }
  bool string(string_t& v) { return add(Json(std::move(v))); }
  bool binary(binary_t&) { return fail("binary values are not JSON text"); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(string_t& k) {
    Level& l = stack_.back();
    if (l.node->contains(k)) {
      l.key = k;
      return fail("duplicate key '" + where() + "' (each key once per object)");
    }
    l.key = std::move(k);
    return true;
  }
  template <class E>
  bool parse_error(std::size_t, const std::string&, const E& ex) {
    return fail(std::string("malformed JSON: ") + ex.what());
  }

  Json root;
  std::string error;

 private:
  struct Level {
    Json* node;
    std::string key;  // objects: the key being read
  };
  bool add(Json v) { return place(std::move(v)) != nullptr; }
  Json* place(Json v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    Level& l = stack_.back();
    if (l.node->is_array()) {
      l.node->push_back(std::move(v));
      return &l.node->back();
    }
    return &((*l.node)[l.key] = std::move(v));
  }
  bool open(Json v) {
    if (stack_.size() >= static_cast<std::size_t>(kMaxJsonDepth))
      return fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels (at '" + where().substr(0, 60) + "...')");
    stack_.push_back(Level{place(std::move(v)), ""});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
  // the path of the value being read, e.g. model.joints.k_r or axes[2]
  std::string where() const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Level& l = stack_[i];
      // an enclosing array holds the open value last; the innermost one gets the next
      const std::size_t n = l.node->size() - (i + 1 < stack_.size() ? 1 : 0);
      if (l.node->is_array()) p += "[" + std::to_string(n) + "]";
      else p += (p.empty() ? "" : ".") + l.key;
    }
    return p.empty() ? "(top level)" : p;
  }
  bool fail(const std::string& msg) {
    if (error.empty()) error = msg;
    return false;
  }
  std::vector<Level> stack_;
};

}  // namespace

Json parse_json_strict(const std::string& text, const std::string& name) {
  StrictBuilder b;
  bool ok = false;
  try {
    ok = Json::sax_parse(text, &b);
  } catch (const Json::exception& e) {  // e.g. a number too large for a double
    throw ConfigError(name, std::string("unreadable JSON: ") + e.what());
  }
  if (!ok) throw ConfigError(name, b.error.empty() ? "malformed JSON" : b.error);
  return std::move(b.root);
}

}  // namespace reinit
