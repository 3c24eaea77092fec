// Files in and out: strict, bounded config reading; outputs that never replace a device node,
// a FIFO or a symbolic link; write failures that are I/O failures (exit 1), not bad input.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "core/io/config_io.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_json_strict(text, "t.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string nested(int depth) { return std::string(static_cast<size_t>(depth), '[') + std::string(static_cast<size_t>(depth), ']'); }

// a private folder with its own device nodes: never the system's /dev
std::string node_dir(const std::string& name) {
  const std::string d = test::temp_dir() + "/" + name;
  std::filesystem::create_directories(d);
  return d;
}

using test::is_char_device;

}  // namespace

TEST_CASE("JSON is parsed strictly: duplicate keys and deep nesting are errors naming where", "[io][config]") {
  CHECK_THAT(error_of(R"({"model": {"joints": {"k_r": 1, "k_r": 2}}})"),
             Contains("t.json") && Contains("duplicate key 'model.joints.k_r'"));
  CHECK_THAT(error_of(R"({"axes": [{"path": "dt"}, {"path": "dt", "path": "x"}]})"), Contains("'axes[1].path'"));
  CHECK_THAT(error_of(R"({"a": [[1], [2, {"b": 0, "b": 1}]]})"), Contains("'a[1][1].b'"));
  // 150 000 levels crashed nlohmann's recursive copy (SIGSEGV); the limit refuses them
  CHECK_THAT(error_of("{\"_c\": " + nested(150000) + "}"), Contains("nested deeper than 64"));
  CHECK(error_of(nested(kMaxJsonDepth)).empty());
  CHECK_THAT(error_of(nested(kMaxJsonDepth + 1)), Contains("nested deeper"));
  CHECK_THAT(error_of("{\"dt\": 0.0005,,}"), Contains("malformed JSON"));
  CHECK_THAT(error_of("{\"dt\": 1e400}"), Contains("t.json"));
  // what parses is what nlohmann's own parser gives
  const std::string ok = R"({"b": [1, 2.5, -3, 18446744073709551615, "x", null, true, {}], "a": {"c": []}})";
  CHECK(parse_json_strict(ok, "ok").dump() == Json::parse(ok).dump());
}

TEST_CASE("integers out of range are refused, whatever their JSON type", "[io][config]") {
  long long v = 0;
  CHECK(!integer_in(Json::parse("18446744073709551615"), -1, 100000, v));  // became -1 by a cast
  CHECK(!integer_in(Json::parse("9223372036854775808"), -1, 100000, v));
  CHECK(!integer_in(Json::parse("-2"), -1, 100000, v));
  CHECK(!integer_in(Json::parse("2.0"), -1, 100000, v));
  CHECK(!integer_in(Json::parse("\"3\""), -1, 100000, v));
  REQUIRE(integer_in(Json::parse("-1"), -1, 100000, v));
  CHECK(v == -1);
  REQUIRE(integer_in(Json::parse("100000"), -1, 100000, v));
  CHECK(v == 100000);
  try {
    scenario_from_json(Json::parse(R"({"stop": {"horizon": 18446744073709551615}})"));
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK_THAT(e.what(), Contains("stop.horizon") && Contains("18446744073709551615"));
  }
}

TEST_CASE("configs are bounded regular files or standard input", "[io][cli]") {
  const std::string d = node_dir("inputs");
  REQUIRE(::mknod((d + "/zero").c_str(), S_IFCHR | 0666, makedev(1, 5)) == 0);
  REQUIRE(::mknod((d + "/urandom").c_str(), S_IFCHR | 0666, makedev(1, 9)) == 0);
  REQUIRE(::mkfifo((d + "/fifo").c_str(), 0666) == 0);
  for (const char* name : {"zero", "urandom", "fifo"}) {
    INFO(name);
    // /dev/zero grew memory without bound, /dev/urandom ended in bad_alloc after 18 s
    const test::Ran r = test::run_reinit("simulate " + d + "/" + name, "timeout 20");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(name) && Contains("not a regular file"));
  }
  const std::string cfg = test::write_temp("stdin_cfg.json", R"({"stop": {"duration": 0.3}})");
  const std::string out = d + "/from_stdin.json";
  const test::Ran r = test::run_reinit("simulate - -o " + out + " < " + cfg);
  REQUIRE(r.code == 0);
  CHECK(read_json_file(out)["config"]["stop"]["duration"].get<double>() == 0.3);
  CHECK(read_json_file(out)["config_file"] == "-");
  const test::Ran big = test::run_reinit("simulate - < " + d + "/zero", "timeout 20");
  CHECK(big.code == 2);
  CHECK_THAT(big.err, Contains("stdin") && Contains("more than"));
  const std::string deep = test::write_temp("deep.json", "{\"_c\": " + nested(150000) + "}");
  const test::Ran dr = test::run_reinit("simulate " + deep);
  CHECK(dr.code == 2);
  CHECK_THAT(dr.err, Contains("nested deeper"));
  const std::string dup = test::write_temp("dup.json", R"({"dt": 0.001, "dt": 0.0005})");
  const test::Ran du = test::run_reinit("simulate " + dup);
  CHECK(du.code == 2);
  CHECK_THAT(du.err, Contains("duplicate key 'dt'"));
}

TEST_CASE("an output that is a device or a FIFO is written in place, a link keeps pointing", "[io][cli]") {
  const std::string d = node_dir("outputs");
  const std::string null = d + "/null", full = d + "/full";
  REQUIRE(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0);  // a private /dev/null
  REQUIRE(::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0);  // a private /dev/full
  const std::string cfg = test::write_temp("short_dev.json", R"({"stop": {"duration": 0.3}})");
  // the atomic write renamed a temp file over the node: -o /dev/null replaced /dev/null
  const test::Ran r = test::run_reinit("simulate " + cfg + " -o " + null + " -t " + d + "/t.csv");
  CHECK(r.code == 0);
  CHECK(is_char_device(null));
  const test::Ran t = test::run_reinit("simulate " + cfg + " -o " + d + "/s.json -t " + null);
  CHECK(t.code == 0);
  CHECK(is_char_device(null));
  // a write that fails is a run failure (exit 1), and the node stays
  const test::Ran f = test::run_reinit("simulate " + cfg + " -o " + full);
  CHECK(f.code == 1);
  CHECK_THAT(f.err, Contains("No space left"));
  CHECK(is_char_device(full));
  for (const auto& e : std::filesystem::directory_iterator(d))  // no temp files left behind
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  // a FIFO is opened and written, never replaced
  const std::string fifo = d + "/fifo", got = d + "/got.json";
  REQUIRE(::mkfifo(fifo.c_str(), 0666) == 0);
  const test::Ran ff = test::run_reinit("simulate " + cfg + " -o " + fifo, "cat " + fifo + " > " + got + " &");
  CHECK(ff.code == 0);
  if (ff.code != 0) {  // reinit never opened the FIFO: open and close it, so that cat sees its end
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  Json summary;
  for (int i = 0; i < 500 && summary.is_null(); ++i) {  // the reader may still be writing
    summary = Json::parse(test::read_text(got), nullptr, false);
    if (summary.is_discarded()) summary = Json();
    if (summary.is_null()) ::usleep(10000);
  }
  CHECK(summary["config"]["stop"]["duration"].get<double>() == 0.3);
  // through a symbolic link: the file it names is replaced, the link stays
  const std::string real = d + "/real.json", link = d + "/link.json";
  test::write_temp("outputs/real.json", "old");
  REQUIRE(::symlink("real.json", link.c_str()) == 0);
  REQUIRE(::chmod(real.c_str(), 0600) == 0);
  CHECK(test::run_reinit("simulate " + cfg + " -o " + link).code == 0);
  REQUIRE(::lstat(link.c_str(), &st) == 0);
  CHECK(S_ISLNK(st.st_mode));
  REQUIRE(::stat(real.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);  // the replaced file keeps its permissions
  CHECK(read_json_file(real)["config"]["stop"]["duration"].get<double>() == 0.3);
}

TEST_CASE("write_file_atomic refuses what it must not replace", "[io]") {
  const std::string d = node_dir("refuse");
  REQUIRE(::mkfifo((d + "/fifo").c_str(), 0666) == 0);
  CHECK(output_kind(d + "/fifo", "-o") == OutputKind::stream);
  CHECK(output_kind(d + "/none", "-o") == OutputKind::absent);
  CHECK_THROWS_WITH(output_kind(d, "--csv"), Contains("--csv") && Contains("directory"));
  const std::string blk = d + "/blk";
  REQUIRE(::mknod(blk.c_str(), S_IFBLK | 0600, makedev(7, 0)) == 0);
  CHECK_THROWS_WITH(write_file_atomic(blk, "x"), Contains("block device"));
  struct stat st {};
  REQUIRE(::lstat(blk.c_str(), &st) == 0);
  CHECK(S_ISBLK(st.st_mode));
  CHECK(same_file(d + "/none", d + "/./none"));
  CHECK(!same_file(d + "/none", d + "/other"));
  CHECK(!same_file("-", "-"));
  CHECK(utf8_or_escaped("caf\xc3\xa9.json") == "caf\xc3\xa9.json");
  CHECK(utf8_or_escaped("\xff\xfe.json") == "\\xFF\\xFE.json");
  CHECK(utf8_or_escaped("a\xed\xa0\x80z") == "a\\xED\\xA0\\x80z");  // a surrogate is not UTF-8
}
