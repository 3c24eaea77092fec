// --shard auto: the same command on any array engine. The shard index (and count) come from
// Slurm job arrays (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT), Kubernetes Indexed Jobs
// (JOB_COMPLETION_INDEX, with the count given as auto/N) or AWS Batch array jobs
// (AWS_BATCH_JOB_ARRAY_INDEX, AWS_BATCH_JOB_ARRAY_SIZE); the shard run is the one that
// --shard I/N names, bit for bit, for sweep, critical and mfpt; without a variable, or with one
// that is not a shard, the run exits 2 naming it.
#include <catch2/catch.hpp>

#include <string>

#include "core/io/config_io.h"
#include "tests/test_util.h"

using namespace reinit;
using Catch::Matchers::Contains;

namespace {

// the array engines' variables unset first, so that the machine's own do not leak in
const std::string kClean =
    "env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_COUNT -u SLURM_ARRAY_TASK_MIN -u SLURM_ARRAY_TASK_STEP "
    "-u JOB_COMPLETION_INDEX -u AWS_BATCH_JOB_ARRAY_INDEX -u AWS_BATCH_JOB_ARRAY_SIZE";

const char* kSweep = R"({"base": {"pushes": [{"force": 40, "onset": {"after": "left_bsp", "index": 1, "delay": 0.2}}],
    "stop": {"duration": 3}},
  "axes": [{"path": "pushes[0].force", "values": [0, 60, 250]}, {"path": "phi_c_schedule.values[0]", "values": [-0.2, 0.0]}],
  "horizon": 3})";
const char* kMfpt = R"({"push_process": {"probability": 0.7, "force": {"uniform": [40, 140]}, "delay": {"uniform": [0.05, 0.25]},
    "duration": 0.1, "max_steps": 4}, "stop": {"duration": 5}, "realisations": 6, "seed": 3})";
const char* kCritical = R"({"base": {"pushes": [{"force": 40, "onset": {"after": "left_bsp", "index": 1, "delay": 0.2}}],
    "stop": {"duration": 3}},
  "axes": [{"path": "pushes[0].onset.delay", "values": [0.1, 0.2, 0.3]},
           {"path": "pushes[0].force", "linspace": {"start": 0, "stop": 200}, "critical": true, "tolerance": 5}],
  "horizon": 3})";

// the output of `reinit COMMAND CONFIG --shard SHARD` with the environment `env`, less what
// differs between two runs of one shard (timing, the machine)
Json shard_output(const std::string& command, const std::string& config, const std::string& shard,
                  const std::string& env, const std::string& name) {
  const std::string out = test::temp_dir() + "/" + name + ".json";
  const test::Ran r = test::run_reinit(command + " " + config + " -j 1 --shard " + shard + " -o " + out, kClean + " " + env);
  INFO(r.err);
  REQUIRE(r.code == 0);
  Json j = Json::parse(test::read_text(out));
  j.erase("run");
  return j;
}

}  // namespace

TEST_CASE("shard auto takes the shard from Slurm, Kubernetes and AWS Batch, the same bits as --shard I/N",
          "[shard][cluster]") {
  const std::string sweep = test::write_temp("auto_sweep.json", kSweep);
  const Json expected = shard_output("sweep", sweep, "1/3", "", "sweep_1_3");
  CHECK(shard_output("sweep", sweep, "auto", "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3", "slurm") == expected);
  // a rerun of some shards: --array=1,2 makes a sparse array whose count is not the shards'
  CHECK(shard_output("sweep", sweep, "auto/3",
                     "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=1", "slurm_rerun") == expected);
  CHECK(shard_output("sweep", sweep, "auto/3", "JOB_COMPLETION_INDEX=1", "k8s") == expected);
  CHECK(shard_output("sweep", sweep, "auto", "AWS_BATCH_JOB_ARRAY_INDEX=1 AWS_BATCH_JOB_ARRAY_SIZE=3", "aws") == expected);
  // a different shard is not the same run (the test can tell shards apart)
  CHECK(shard_output("sweep", sweep, "0/3", "", "sweep_0_3") != expected);

  const std::string mfpt = test::write_temp("auto_mfpt.json", kMfpt);
  CHECK(shard_output("mfpt", mfpt, "auto", "SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=2", "mfpt_slurm") ==
        shard_output("mfpt", mfpt, "0/2", "", "mfpt_0_2"));
  const std::string critical = test::write_temp("auto_critical.json", kCritical);
  CHECK(shard_output("critical", critical, "auto/2", "JOB_COMPLETION_INDEX=1", "critical_k8s") ==
        shard_output("critical", critical, "1/2", "", "critical_1_2"));
}

TEST_CASE("shard auto without an array engine's variable, or with one that is no shard, exits 2 naming it",
          "[shard][cluster]") {
  const std::string sweep = test::write_temp("auto_sweep_bad.json", kSweep);
  struct Case {
    const char* env;
    const char* shard;
    const char* says;
  };
  const Case cases[] = {
      {"", "auto", "none of SLURM_ARRAY_TASK_ID (Slurm job arrays), JOB_COMPLETION_INDEX"},
      {"JOB_COMPLETION_INDEX=2", "auto", "give the count of completions: --shard auto/N"},
      {"SLURM_ARRAY_TASK_ID=2", "auto", "SLURM_ARRAY_TASK_COUNT is not"},
      {"SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=3", "auto", "not 0-1 in steps of 1"},
      {"SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=3", "auto", "SLURM_ARRAY_TASK_ID = 3 is not a shard of 3"},
      {"AWS_BATCH_JOB_ARRAY_INDEX=1", "auto", "AWS_BATCH_JOB_ARRAY_SIZE is not"},
      {"AWS_BATCH_JOB_ARRAY_INDEX=-1 AWS_BATCH_JOB_ARRAY_SIZE=3", "auto", "AWS_BATCH_JOB_ARRAY_INDEX is '-1'"},
      {"JOB_COMPLETION_INDEX=x", "auto/4", "JOB_COMPLETION_INDEX is 'x'"},
      {"JOB_COMPLETION_INDEX=1", "auto/0", "expected auto/N with a count N >= 1"},
      {"", "3/2", "expected I/N with 0 <= I < N, or auto"},
  };
  for (const Case& c : cases) {
    INFO(c.env << " --shard " << c.shard);
    const test::Ran r = test::run_reinit("sweep " + sweep + " --dry-run --shard " + c.shard, kClean + " " + c.env);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("--shard") && Contains(c.says));
  }
}
