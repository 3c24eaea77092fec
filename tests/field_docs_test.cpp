// The field table of `reinit defaults --describe` and docs/config.md: every scenario field
// the JSON writer writes, each with a unit, default, range and description, and the docs
// holding the table as the command prints it.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "core/engine/report.h"
#include "core/model/field_docs.h"
#include "tests/test_util.h"

using namespace reinit;

namespace {

// the leaves of a scenario document, list indices as "[]"
void leaves(const Json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) leaves(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    out.insert(path);
    for (const Json& e : j) leaves(e, path + "[]", out);
  } else {
    out.insert(path);
  }
}

}  // namespace

TEST_CASE("every scenario field has a unit, default, range and description", "[config][docs]") {
  Scenario s;
  s.pushes.emplace_back();  // so that the writer writes a push's fields too
  s.perturb.emplace_back();  // and a perturbation's
  std::set<std::string> written;
  leaves(to_json(s), "", written);
  std::set<std::string> described;
  std::string missing;
  for (const FieldDoc& f : scenario_fields()) {
    described.insert(f.path);
    if (f.description.empty()) missing += " " + f.path;
    CHECK(!f.default_text.empty());
    CHECK(!f.range_text.empty());
  }
  INFO("fields without a line in core/model/field_descriptions.cpp:" << missing);
  CHECK(missing.empty());
  CHECK(written == described);
  CHECK(field_description("model.joints.k_r") == "passive knee-stop stiffness");
  CHECK(field_description("no.such.field").empty());
  // and no line of the table names a field that is gone
  for (const std::string& p : described_field_paths()) {
    INFO("core/model/field_descriptions.cpp describes " << p);
    CHECK(described.count(p) == 1);
  }
}

TEST_CASE("docs/config.md holds the field table", "[config][docs]") {
  const std::string table = fields_markdown();
  CHECK(test::read_text(test::source_path("docs/config.md")).find(table) != std::string::npos);
  CHECK(table.find("| `model.joints.k_r` | 2000 | N m/rad | [0, 1e9] | passive knee-stop stiffness |") != std::string::npos);
  CHECK(table.find("| `pushes[].onset.index` | 0 | 1 | integer in [0, 100000] |") != std::string::npos);
}
