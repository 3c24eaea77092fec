// Sweep journals are checked, not trusted: a file that is not this sweep's journal is left as
// it is, and a cell line that was edited, damaged or holds values no run gives is refused by
// its line number, with nothing dropped.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sweep/store/cell_check.h"
#include "sweep/store/journal.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

SweepConfig tiny_sweep(int n) {
  return sweep_from_json(Json::parse(R"({"base": {"pushes": [{"force": 10}], "stop": {"duration": 2}},
      "axes": [{"path": "pushes[0].force", "linspace": {"start": 0, "stop": 100, "count": )" + std::to_string(n) + "}}]}"));
}

void spit(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary | std::ios::trunc) << text; }

// a cell a run could give
CellResult cell(int k) {
  CellResult c;
  c.done = true;
  c.outcome = k % 3 == 0 ? CellOutcome::fell_backward : CellOutcome::walking;
  c.bsps_survived = k % 7;
  c.time_to_fall = k % 3 == 0 ? 0.25 * k : NAN;
  c.distance = 1.5 + k;
  c.min_hip_height = 0.8;
  c.steps_to_recover = k % 3 == 0 ? -1 : 2;
  return c;
}

// a journal of `cfg` with cells 0..n-1 written
std::string journal_with(const SweepConfig& cfg, const std::string& name, size_t n) {
  const std::string path = test::temp_dir() + "/" + name;
  fs::remove(path);
  std::vector<CellResult> cells(cfg.cells());
  size_t loaded = 0;
  Journal j(path, cfg, Shard{}, false, cells, loaded);
  for (size_t i = 0; i < n; ++i) j.append(i, cell(static_cast<int>(i)));
  return path;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// what opening the journal says ("" = it loads), and how many cells it loaded
std::string open_error(const SweepConfig& cfg, const std::string& path, size_t* loaded = nullptr) {
  std::vector<CellResult> cells(cfg.cells());
  size_t n = 0;
  try {
    Journal j(path, cfg, Shard{}, false, cells, n);
  } catch (const ConfigError& e) {
    return e.what();
  }
  if (loaded) *loaded = n;
  return "";
}

}  // namespace

TEST_CASE("a file at OUT.journal that is not this sweep's journal is left as it is", "[sweep][journal]") {
  const SweepConfig cfg = tiny_sweep(3);
  const std::string d = test::temp_dir();
  const std::string cfg_path = test::write_temp("foreign_cfg.json", cfg.echo.dump());
  // a one-line text file without a newline was truncated and overwritten
  for (const std::string& text : {std::string("hello"), std::string(""), std::string("{\"a\": 1}\n"),
                                  std::string("\x01\x02\xff"), std::string("{\"journal\": \"reinit-sweep\"")}) {
    INFO(text);
    const std::string out = d + "/foreign_map.json";
    spit(out + ".journal", text);
    const test::Ran r = test::run_reinit("sweep " + test::write_temp("foreign.json",
        R"({"base": {"pushes": [{"force": 10}], "stop": {"duration": 1}}, "axes": [{"path": "pushes[0].force", "values": [0, 5]}]})") +
        " -o " + out);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(out + ".journal") && Contains("not a reinit sweep journal"));
    CHECK(test::read_text(out + ".journal") == text);
    CHECK(!fs::exists(out));
  }
  CHECK(is_sweep_journal(journal_with(cfg, "real.journal", 1)));
  CHECK(!is_sweep_journal(cfg_path));
  CHECK(!is_sweep_journal(d + "/no_such_file"));
}

TEST_CASE("an edited or damaged journal line is refused by its number, and nothing is dropped",
          "[sweep][journal]") {
  const SweepConfig cfg = tiny_sweep(92);
  const std::string path = journal_with(cfg, "damaged.json.journal", 92);
  const std::string good = test::read_text(path);
  size_t loaded = 0;
  REQUIRE(open_error(cfg, path, &loaded).empty());
  CHECK(loaded == 92);
  const std::vector<std::string> lines = lines_of(good);
  REQUIRE(lines.size() == 93);  // the header and 92 cells
  const std::string mid = lines[46];  // cell 45, a fall: "o":2, "t":11.25
  REQUIRE(mid.find("\"o\":2") != std::string::npos);
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string l = mid;
    const size_t at = l.find(from);
    REQUIRE(at != std::string::npos);
    return l.replace(at, from.size(), to);
  };
  // a flipped outcome, t = -5, d = 1e308, a string for a number, a truncated line, junk:
  // each was read or cut the journal there, dropping the 46 valid cells after it
  const std::string edits[] = {replaced("\"o\":2", "\"o\":0"), replaced("\"t\":11.25", "\"t\":-5"),
                               replaced("\"d\":46.5", "\"d\":1e308"), replaced("\"b\":3", "\"b\":\"3\""),
                               mid.substr(0, mid.size() / 2), "garbage"};
  for (const std::string& bad : edits) {
    INFO(bad);
    std::vector<std::string> l = lines;
    l[46] = bad;
    spit(path, joined(l));
    CHECK_THAT(open_error(cfg, path), Contains(path) && Contains("line 47"));
    CHECK(test::read_text(path) == joined(l));  // refused, not cut short
  }
  // without the bad line the other 91 cells load: nothing after it was lost
  std::vector<std::string> l = lines;
  l.erase(l.begin() + 46);
  spit(path, joined(l));
  REQUIRE(open_error(cfg, path, &loaded).empty());
  CHECK(loaded == 91);
  // a torn last line (a kill during its write) is still dropped, and the rest loads
  spit(path, good + mid.substr(0, 20));
  REQUIRE(open_error(cfg, path, &loaded).empty());
  CHECK(loaded == 92);
  CHECK(test::read_text(path) == good);
}

TEST_CASE("journal cells are range-checked even with a matching checksum", "[sweep][journal]") {
  CHECK(cell_value_problem(cell(3)).empty());
  CHECK(cell_value_problem(cell(4)).empty());
  CellResult c = cell(3);
  c.time_to_fall = -5;
  CHECK_THAT(cell_value_problem(c), Contains("time_to_fall -5"));
  c = cell(3);
  c.distance = 1e308;
  CHECK_THAT(cell_value_problem(c), Contains("distance 1e+308"));
  c = cell(4);
  c.time_to_fall = 2;  // a fall time on a walking cell
  CHECK_THAT(cell_value_problem(c), Contains("time_to_fall on a walking cell"));
  c = cell(4);
  c.bsps_survived = -3;
  CHECK_THAT(cell_value_problem(c), Contains("bsps_survived -3"));
  // a line forged with its checksum recomputed is still refused by the range check
  const SweepConfig cfg = tiny_sweep(4);
  const std::string path = journal_with(cfg, "forged.json.journal", 0);
  c = cell(3);
  c.time_to_fall = -5;
  const std::string body = cell_to_json(1, c).dump();
  { std::ofstream(path, std::ios::app) << body.substr(0, body.size() - 1) << ",\"c\":\"" << fnv1a_hex(body) << "\"}\n"; }
  CHECK_THAT(open_error(cfg, path), Contains("line 2") && Contains("time_to_fall -5"));
}
