// The `coop` tool end to end: errors and exit codes, a short run, a batch with a crashing
// worker, summarize.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/trial/record.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + COOP_EXE + std::string(" ") + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coop_cli_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Cli, BadScenarioExitsNonZeroWithFileAndLine) {
  const fs::path dir = temp_dir("bad");
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "extends: " << fs::absolute("scenarios/arena1.yaml").string()
                     << "\nbox:\n  mass_kg: -3\n";
  const Result r = run("run " + bad.string() + " --out " + (dir / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(bad.string() + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mass_kg"), std::string::npos) << r.output;
  // The same through batch: nothing starts.
  const Result b =
      run("batch scenarios/exp_a.yaml " + bad.string() + " --out " + (dir / "out").string());
  EXPECT_NE(b.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "out" / "trials" / "exp_a"));
}

TEST(Cli, MissingFileUnknownOptionAndBadSetAreErrors) {
  const Result missing = run("run scenarios/no_such_file.yaml");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("no_such_file.yaml"), std::string::npos) << missing.output;
  const Result unknown = run("run scenarios/exp_a.yaml --frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("unknown option '--frobnicate'"), std::string::npos)
      << unknown.output;
  const Result bad_set = run("run scenarios/exp_a.yaml --set box.mass_kg");
  EXPECT_NE(bad_set.exit_code, 0);
  EXPECT_NE(bad_set.output.find("--set"), std::string::npos) << bad_set.output;
  const Result bad_key = run("run scenarios/exp_a.yaml --set box.mass_kgg=1");
  EXPECT_NE(bad_key.exit_code, 0);
  EXPECT_NE(bad_key.output.find("mass_kgg"), std::string::npos) << bad_key.output;
  // A trial seed past 2^64 − 1 and an empty output folder are errors, not a wrap or a default.
  const Result wrap = run("run scenarios/exp_a.yaml --seed 18446744073709551615 --trial 1");
  EXPECT_EQ(wrap.exit_code, 2);
  EXPECT_NE(wrap.output.find("overflows 64 bits"), std::string::npos) << wrap.output;
  const Result wrap_batch = run("batch scenarios/exp_a.yaml --seed 18446744073709551614");
  EXPECT_EQ(wrap_batch.exit_code, 2);
  EXPECT_NE(wrap_batch.output.find("exp_a.yaml"), std::string::npos) << wrap_batch.output;
  const Result empty_out = run("run scenarios/exp_a.yaml --out ''");
  EXPECT_EQ(empty_out.exit_code, 2);
  EXPECT_NE(empty_out.output.find("--out"), std::string::npos) << empty_out.output;
  EXPECT_NE(run("").exit_code, 0);
  EXPECT_NE(run("frobnicate").exit_code, 0);
  EXPECT_NE(run("summarize /nonexistent/dir").exit_code, 0);
}

// Batch of 3 short trials, one of whose workers aborts: its trial is an error record, the
// others are kept, and summarize rebuilds the same tables from the per-trial files.
TEST(Cli, BatchRecordsACrashedWorkerAndSummarizeRoundTrips) {
  const fs::path dir = temp_dir("batch");
  const Result r =
      run("batch scenarios/exp_a.yaml --trials 3 -j 2 --timelapse-trials 1 --set "
          "experiment.time_limit_s=4 "
          "--out " +
              dir.string(),
          "COOP_WORKER_ABORT_TRIAL=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto recs = coop::trial::read_records_jsonl((dir / "records.jsonl").string());
  ASSERT_EQ(recs.size(), 3u) << r.output;
  EXPECT_EQ(recs[0].trial, 0);
  EXPECT_EQ(recs[0].outcome, coop::trial::Outcome::kTimeout);
  EXPECT_EQ(recs[1].outcome, coop::trial::Outcome::kError);
  EXPECT_NE(recs[1].stop_reason.find("signal"), std::string::npos) << recs[1].stop_reason;
  EXPECT_EQ(recs[2].outcome, coop::trial::Outcome::kTimeout);
  EXPECT_EQ(recs[2].seed, recs[0].seed + 2);
  for (const char* f : {"summary.md", "summary.csv", "records.csv", "plots/exp_a_box_paths.png",
                        "plots/exp_a_trial_0_timelapse.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The histogram is of successful trials: none here (4 s trials all time out).
  EXPECT_FALSE(fs::exists(dir / "plots/exp_a_final_distance_hist.png"));

  std::stringstream before;
  before << std::ifstream(dir / "summary.md").rdbuf();
  fs::remove(dir / "summary.md");
  const Result s = run("summarize " + dir.string());
  EXPECT_EQ(s.exit_code, 0) << s.output;
  std::stringstream after;
  after << std::ifstream(dir / "summary.md").rdbuf();
  EXPECT_EQ(before.str(), after.str());
  EXPECT_NE(after.str().find("| exp_a | 3 | 0 | 2 | 1 |"), std::string::npos) << after.str();
}

}  // namespace
