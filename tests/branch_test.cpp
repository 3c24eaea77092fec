// reinit branch: bad options exit 2 naming the option; a short branch continues the gait from
// value to value with multipliers per value; a killed run resumes from its journal to the same
// document; a gait lost on the way is reported with its reason.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/io/config_io.h"
#include "sweep/config/grid.h"
#include "sweep/store/journal.h"
#include "tests/test_util.h"

using namespace reinit;
using test::Ran;
using test::temp_dir;
using test::write_temp;

namespace {

const std::string& short_config() {
  static const std::string p = write_temp("branch_base.json", R"({"start": "snapshot", "dt": 0.0005})");
  return p;
}

std::string branch_args(const std::string& out) {
  return "branch " + short_config() + " --param model.joints.k_r --from 2000 --to 1800 --steps 2 --duration 3 -o " + out;
}

}  // namespace

TEST_CASE("branch: bad options exit 2 naming the option", "[cli][branch]") {
  using Catch::Matchers::Contains;
  const std::string out = temp_dir() + "/bad_branch.json";
  const std::string base = "branch " + short_config() + " -o " + out + " ";
  Ran r = test::run_reinit(base + "--param joints.k_r --from 1 --to 2 --steps 1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--param"));
  r = test::run_reinit(base + "--param model.joints.nope --from 1 --to 2 --steps 1");
  CHECK(r.code == 2);
  r = test::run_reinit(base + "--param model.joints.k_r --from 2000 --to 1000 --steps 0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--steps"));
  r = test::run_reinit(base + "--param model.joints.k_r --from 2000 --to -5 --steps 2");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("k_r"));
  CHECK(!std::filesystem::exists(out));
}

TEST_CASE("branch: the gait followed from value to value, with resume", "[cli][branch]") {
  const std::string out = temp_dir() + "/branch.json", resumed = temp_dir() + "/branch_resumed.json";
  const Ran r = test::run_reinit(branch_args(out));
  REQUIRE(r.code == 0);
  const Json b = read_json_file(out);
  CHECK(b["format"] == "reinit-branch");
  REQUIRE(b["values"].size() == 3);
  CHECK(b["lost"].is_null());
  CHECK(b["ended"].is_null());
  for (const Json& row : b["values"]) {
    CHECK(row["snapshot"]["converged"] == true);
    CHECK(row["walking"]["outcome"] == "walking");
    CHECK(row["stability"]["ok"] == true);
    CHECK(row["stability"]["dominant_modulus"].get<double>() < 1.0);
    CHECK(row["stability"]["multipliers"].size() == 39);
  }
  CHECK(b["values"][2]["value"].get<double>() == 1800.0);
  CHECK(!std::filesystem::exists(out + ".journal"));
  // killed after the first value, then resumed: the same values
  REQUIRE(test::kill_when_journalled({"branch", short_config(), "--param", "model.joints.k_r", "--from", "2000", "--to",
                                      "1800", "--steps", "2", "--duration", "3", "-o", resumed},
                                     resumed + ".journal", 2));
  REQUIRE(std::filesystem::exists(resumed + ".journal"));
  // the header, then one line per value; a line the kill cut short is not resumed
  const size_t journalled = test::count_complete_lines(resumed + ".journal") - 1;
  const Ran again = test::run_reinit(branch_args(resumed));
  REQUIRE(again.code == 0);
  const Json c = read_json_file(resumed);
  CHECK(c["run"]["values_resumed"].get<size_t>() == journalled);
  CHECK(c["values"] == b["values"]);
}

TEST_CASE("branch: where the gait is lost, and why", "[cli][branch]") {
  // one jump from the default knee stop to a tenth of it: no gait is reached by the ramp
  const std::string out = temp_dir() + "/branch_lost.json";
  const Ran r = test::run_reinit("branch " + short_config() +
                                 " --param model.joints.k_r --from 2000 --to 200 --steps 1 --duration 3 -o " + out);
  REQUIRE(r.code == 0);
  const Json b = read_json_file(out);
  REQUIRE(b["values"].size() == 2);
  REQUIRE(b["lost"].is_object());
  CHECK(b["lost"]["value"].get<double>() == 200.0);
  CHECK(b["lost"]["reason"].get<std::string>().find("no gait") != std::string::npos);
  REQUIRE(b["ended"].is_object());
  CHECK(b["ended"]["value"].get<double>() == 200.0);
}

TEST_CASE("branch: a journal line edited is refused, re-checksummed or not, and two runs cannot share one",
          "[cli][branch][journal]") {
  using Catch::Matchers::Contains;
  const std::string out = test::temp_dir() + "/branch_edit.json", journal = out + ".journal";
  std::filesystem::remove(journal);
  REQUIRE(test::kill_when_journalled({"branch", short_config(), "--param", "model.joints.k_r", "--from", "2000", "--to",
                                      "1800", "--steps", "2", "--duration", "3", "-o", out},
                                     journal, 2));
  const std::string text = test::read_text(journal);
  const size_t nl = text.find('\n');
  const std::string head = text.substr(0, nl + 1);
  Json e = Json::parse(text.substr(nl + 1, text.find('\n', nl + 1) - nl - 1));
  e.erase("c");
  REQUIRE(e["row"]["walking"]["speed"].is_number());
  const auto resume_with = [&](const std::string& line) {
    std::ofstream(journal, std::ios::trunc) << head << line;
    return test::run_reinit(branch_args(out));
  };
  // an in-range edit under the old checksum
  Json edited = e;
  edited["row"]["walking"]["speed"] = e["row"]["walking"]["speed"].get<double>() + 0.01;
  Json with_old = edited;
  with_old["c"] = fnv1a_hex(e.dump());
  const Ran a = resume_with(with_old.dump() + "\n");
  CHECK(a.code == 2);
  CHECK_THAT(a.err, Contains("line 2: checksum mismatch"));
  // values no gait gives, re-checksummed
  Json fast = e, other = e;
  fast["row"]["walking"]["speed"] = 99.0;
  other["row"]["value"] = 1234.0;
  for (const Json& bad : {fast, other}) {
    const Ran b = resume_with(journal_io::checked_line(bad));
    CHECK(b.code == 2);
    CHECK_THAT(b.err, Contains("line 2:"));
  }
  // a journal another run holds
  std::ofstream(journal, std::ios::trunc) << head << journal_io::checked_line(e);
  const int fd = ::open(journal.c_str(), O_RDONLY);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX) == 0);
  const Ran held = test::run_reinit(branch_args(out));
  ::close(fd);
  CHECK(held.code == 2);
  CHECK_THAT(held.err, Contains("another reinit branch is writing this journal"));
  // the line as written resumes
  const Ran ok = resume_with(journal_io::checked_line(e));
  CHECK(ok.code == 0);
  CHECK(read_json_file(out)["run"]["values_resumed"] == 1);
}
