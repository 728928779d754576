// The `coop` tool end to end: errors and exit codes, a short run, a batch with a crashing
// worker, summarize.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/trial/record.hpp"
#include "temp_dir.hpp"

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

TEST(Cli, BadScenarioExitsNonZeroWithFileAndLine) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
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
  EXPECT_EQ(run("summarize /nonexistent/dir").exit_code, 2);
  EXPECT_EQ(run("report /nonexistent/dir").exit_code, 2);
  const Result version = run("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.output.rfind("coop ", 0), 0u) << version.output;
  EXPECT_GT(version.output.size(), 7u) << version.output;
  const Result help = run("--help");
  EXPECT_NE(help.output.find("130 interrupted"), std::string::npos) << help.output;
}

TEST(Cli, RunExitsOneOnATimeout) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const Result r =
      run("run scenarios/exp_a.yaml --quiet --set experiment.time_limit_s=2 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto recs = coop::trial::read_records_jsonl((dir / "trials/exp_a/trial_0.json").string());
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].outcome, coop::trial::Outcome::kTimeout);
  EXPECT_EQ(recs[0].scenario_hash.size(), 16u) << recs[0].scenario_hash;
  EXPECT_FALSE(recs[0].version.empty());
}

// libOSMesa and the media module are loaded on use (sim/render): when either is missing, a trial
// that needs it fails at its start with an error naming the file and exit 3; a projected trial
// without media needs neither.
TEST(Cli, MissingRendererOrMediaModuleIsAClearError) {
  const coop::test_support::TempDir tmp;
  const std::string out = " --quiet --set experiment.time_limit_s=1 --out " + tmp.path().string();
  const std::string no_gl = "COOP_OSMESA_LIBRARY=libcoop_test_no_osmesa.so.8";
  const Result pixels = run("run scenarios/exp_a.yaml" + out, no_gl);
  EXPECT_EQ(pixels.exit_code, 3) << pixels.output;
  EXPECT_NE(pixels.output.find("cannot load libcoop_test_no_osmesa.so.8"), std::string::npos)
      << pixels.output;
  const Result projected =
      run("run scenarios/exp_a.yaml --set observer.mode=projected --set eye.mode=projected" + out,
          no_gl);
  EXPECT_EQ(projected.exit_code, 1) << projected.output;  // the 1-s timeout: it ran
  const std::string no_media = "COOP_MEDIA_MODULE=/nonexistent/coop_media.so";
  const Result media = run("run scenarios/exp_a.yaml --timelapse" + out, no_media);
  EXPECT_EQ(media.exit_code, 3) << media.output;
  EXPECT_NE(media.output.find("/nonexistent/coop_media.so"), std::string::npos) << media.output;
  EXPECT_NE(media.output.find("COOP_MEDIA_MODULE"), std::string::npos) << media.output;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Re-running resumes (finished trials untouched, counted as skipped); a changed scenario is
// refused and touches nothing; --force keeps the old records; --fresh starts again, saying so.
TEST(Cli, BatchResumesAndRefusesAChangedScenario) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const std::string base = "batch scenarios/exp_a.yaml -j 2 --no-progress --timelapse-trials 0 ";
  const std::string limit = "--set experiment.time_limit_s=3 --out " + dir.string();
  const Result first = run(base + "--trials 2 " + limit);
  EXPECT_EQ(first.exit_code, 1) << "every trial timed out\n" << first.output;
  const fs::path rec0 = dir / "trials/exp_a/trial_0.json";
  const std::string before = slurp(rec0);
  ASSERT_FALSE(before.empty()) << first.output;
  const auto mtime = fs::last_write_time(rec0);

  const Result more = run(base + "--trials 3 " + limit);
  EXPECT_EQ(more.exit_code, 1) << more.output;
  EXPECT_NE(more.output.find("2 of 3 trials already done (skipped)"), std::string::npos)
      << more.output;
  EXPECT_EQ(slurp(rec0), before);
  EXPECT_EQ(fs::last_write_time(rec0), mtime) << "a finished trial was run again";
  EXPECT_EQ(coop::trial::read_records_jsonl((dir / "records.jsonl").string()).size(), 3u);

  const std::string changed =
      base + "--trials 3 --set experiment.time_limit_s=4 --out " + dir.string();
  const Result refused = run(changed);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("refusing to mix them"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--fresh"), std::string::npos) << refused.output;
  EXPECT_EQ(slurp(rec0), before);

  const Result forced = run(changed + " --force");
  EXPECT_EQ(forced.exit_code, 1) << forced.output;
  EXPECT_NE(forced.output.find("3 of 3 trials already done"), std::string::npos) << forced.output;
  EXPECT_EQ(slurp(rec0), before);

  const Result fresh = run(changed + " --fresh");
  EXPECT_EQ(fresh.exit_code, 1) << fresh.output;
  EXPECT_NE(fresh.output.find("--fresh: removing 3 earlier records"), std::string::npos)
      << fresh.output;
  const auto recs = coop::trial::read_records_jsonl((dir / "records.jsonl").string());
  ASSERT_EQ(recs.size(), 3u);
  for (const auto& r : recs) EXPECT_DOUBLE_EQ(r.sim_time_s, 4.0) << r.trial;
}

// Records from before schema_version (version 1) resume; a record of an unknown version stops
// the batch and summarize with its file and line, and is left as it was.
TEST(Cli, ResumeReadsOldRecordsAndRefusesAnUnknownSchemaVersion) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const std::string cmd =
      "batch scenarios/exp_a.yaml -j 2 --no-progress --timelapse-trials 0 "
      "--trials 2 --set experiment.time_limit_s=3 --out " +
      dir.string();
  const Result first = run(cmd);
  EXPECT_EQ(first.exit_code, 1) << "every trial timed out\n" << first.output;
  const fs::path rec0 = dir / "trials/exp_a/trial_0.json";
  const fs::path rec1 = dir / "trials/exp_a/trial_1.json";
  const std::string tag = "{\"schema_version\":1,";
  std::string old = slurp(rec0);
  ASSERT_EQ(old.rfind(tag, 0), 0u) << old;
  old.replace(0, tag.size(), "{");
  std::ofstream(rec0) << old;
  const Result resumed = run(cmd);
  EXPECT_EQ(resumed.exit_code, 1) << resumed.output;
  EXPECT_NE(resumed.output.find("2 of 2 trials already done (skipped)"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(slurp(rec0), old) << "an old record was run again";

  std::string newer = slurp(rec1);
  newer.replace(0, tag.size(), "{\"schema_version\":99,");
  std::ofstream(rec1) << newer;
  const Result refused = run(cmd);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("trial_1.json:1"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("schema_version 99"), std::string::npos) << refused.output;
  EXPECT_EQ(slurp(rec1), newer);
  const Result summary = run("summarize " + dir.string());
  EXPECT_EQ(summary.exit_code, 2) << summary.output;
  EXPECT_NE(summary.output.find("trial_1.json:1"), std::string::npos) << summary.output;
}

bool any_process_mentions(const std::string& text) {
  for (const fs::directory_entry& p : fs::directory_iterator("/proc")) {
    std::ifstream in(p.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(text) != std::string::npos && cmd.find("sh\0-c") == std::string::npos) return true;
  }
  return false;
}

// A batch started in the background by a script inherits SIGINT as ignored; SIGINT must still
// stop it: workers stopped, finished records whole, the summary lists the missing trials, exit
// 130. Running the same command again completes the batch.
TEST(Cli, InterruptedBatchKeepsRecordsAndResumes) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  // 60 simulated seconds of A's 130: every trial times out (exit 1 when complete), ~1 s each.
  const std::string args =
      "batch scenarios/exp_a.yaml --trials 6 -j 2 --no-progress --timelapse-trials 0 --set "
      "experiment.time_limit_s=60 --out " +
      dir.string();
  const std::string cmd = std::string(COOP_EXE) + " " + args;
  const std::string first = (dir / "trials/exp_a/trial_0.json").string();
  const std::string script = "sh -c 'trap \"\" INT; " + cmd + " & p=$!; while [ ! -e " + first +
                             " ]; do sleep 0.05; done; kill -INT $p; wait $p; echo rc=$?' 2>&1";
  FILE* p = popen(script.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  EXPECT_NE(out.find("rc=130"), std::string::npos) << out;
  EXPECT_FALSE(any_process_mentions(dir.string() + "\0")) << "a worker outlived the batch";
  const auto recs = coop::trial::read_records_jsonl((dir / "records.jsonl").string());
  ASSERT_GE(recs.size(), 1u) << out;
  ASSERT_LT(recs.size(), 6u) << out;
  for (const auto& r : recs) EXPECT_NE(r.outcome, coop::trial::Outcome::kError) << r.stop_reason;
  EXPECT_NE(slurp(dir / "summary.md").find("trials missing (no record)"), std::string::npos);
  const Result summary = run("summarize " + dir.string());
  EXPECT_EQ(summary.exit_code, 1) << "trials are missing\n" << summary.output;

  const Result resumed = run(args);
  EXPECT_EQ(resumed.exit_code, 1) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(recs.size()) + " of 6 trials already done"),
            std::string::npos)
      << resumed.output;
  EXPECT_EQ(coop::trial::read_records_jsonl((dir / "records.jsonl").string()).size(), 6u);
}

// One batch per grid point (linked keys move together, seeds are points too), sweep.csv with
// one row per point, one plot per metric, and the report.
TEST(Cli, SweepRunsTheCrossProduct) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const Result r =
      run("sweep scenarios/exp_a.yaml --grid behavior.push_min_s,behavior.push_max_s=4:6,5:8 "
          "--seeds 7,8 --trials 1 -j 2 --no-progress --set experiment.time_limit_s=2 --out " +
          dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string csv = slurp(dir / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;
  EXPECT_NE(csv.find("behavior.push_min_s=5__behavior.push_max_s=8__seed=8,5,8,8,1,0,1,0,0,0"),
            std::string::npos)
      << csv;
  for (const char* f : {"plots/sweep_completion_time_s.png", "plots/sweep_path_efficiency.png",
                        "plots/sweep_success_rate.png", "report.html",
                        "behavior.push_min_s=4__behavior.push_max_s=6__seed=7/report.html"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // Two keys swept together: categories on the x axis (no numeric x_value).
  EXPECT_NE(slurp(dir / "plots/data/sweep_points.csv").find("success_rate,seed 7,4:6,,"),
            std::string::npos);
  const auto rec = coop::trial::read_records_jsonl(
      (dir / "behavior.push_min_s=4__behavior.push_max_s=6__seed=7/records.jsonl").string());
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_EQ(rec[0].seed, 7u);
  // Again: every point resumes, nothing runs.
  const Result again =
      run("sweep scenarios/exp_a.yaml --grid behavior.push_min_s,behavior.push_max_s=4:6,5:8 "
          "--seeds 7,8 --trials 1 -j 2 --no-progress --set experiment.time_limit_s=2 --out " +
          dir.string());
  EXPECT_EQ(std::count(again.output.begin(), again.output.end(), '['), 0) << again.output;
  EXPECT_EQ(run("sweep scenarios/exp_a.yaml --grid a,b=1:2,3 --out " + dir.string()).exit_code, 2);
}

// --slurm --dry-run prints the array (one task per chunk) and the merge job, and writes nothing.
TEST(Cli, SlurmDryRunPrintsTheArray) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  const Result r =
      run("batch scenarios/exp_a.yaml --trials 5 --slurm --chunk 2 --partition p1 "
          "--time 0:10:00 --dry-run --out " +
          dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"#SBATCH --array=0-2", "#SBATCH --partition=p1",
                           "#SBATCH --time=0:10:00", "--trial 4", "summarize"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(run("batch scenarios/exp_a.yaml --dry-run").exit_code, 2);
}

// Batch of 3 short trials, one of whose workers aborts: its trial is an error record, the
// others are kept, and summarize rebuilds the same tables from the per-trial files.
TEST(Cli, BatchRecordsACrashedWorkerAndSummarizeRoundTrips) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const Result r =
      run("batch scenarios/exp_a.yaml --trials 3 -j 2 --timelapse-trials 1 --set "
          "experiment.time_limit_s=4 "
          "--out " +
              dir.string(),
          "COOP_WORKER_ABORT_TRIAL=1");
  EXPECT_EQ(r.exit_code, 3) << "a crashed worker is exit code 3\n" << r.output;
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

  // summarize re-makes every figure from the results folder alone.
  fs::remove_all(dir / "plots" / "data");
  for (const char* ext : {".png", ".svg"})
    fs::remove(dir / "plots" / ("exp_a_box_paths" + std::string(ext)));
  std::stringstream before;
  before << std::ifstream(dir / "summary.md").rdbuf();
  fs::remove(dir / "summary.md");
  const Result s = run("summarize " + dir.string());
  EXPECT_EQ(s.exit_code, 3) << "the folder holds an errored trial\n" << s.output;
  EXPECT_NE(s.output.find("trial 1 (seed 1002): error: worker killed by signal"), std::string::npos)
      << s.output;
  std::stringstream after;
  after << std::ifstream(dir / "summary.md").rdbuf();
  EXPECT_EQ(before.str(), after.str());
  EXPECT_NE(after.str().find("| exp_a | 3 | 0 | 2 | 1 | 0.0 % |"), std::string::npos)
      << after.str();
  for (const char* f : {"plots/exp_a_box_paths.png", "plots/exp_a_box_paths.svg",
                        "plots/data/figures.csv", "plots/data/exp_a_paths.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string report = slurp(dir / "report.html");
  EXPECT_NE(report.find("<img src=\"plots/exp_a_box_paths.png\""), std::string::npos);
  EXPECT_NE(report.find("<a href=\"plots/exp_a_box_paths.svg\""), std::string::npos);
}

// Without matplotlib (a python that skips its site packages) a batch stops before any trial
// runs, and says which package to install; so does summarize.
TEST(Cli, MissingMatplotlibStopsABatchBeforeAnyTrial) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const fs::path python = dir / "python-without-site";
  std::ofstream(python) << "#!/bin/sh\nexec python3 -S \"$@\"\n";
  fs::permissions(python, fs::perms::owner_all);
  const std::string env = "COOP_PYTHON=" + python.string();
  const Result r =
      run("batch scenarios/exp_a.yaml --trials 1 --out " + (dir / "out").string(), env);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "trials")) << "a trial ran:\n" << r.output;
}

// One numeric key swept (two keys, as in SweepRunsTheCrossProduct, are categories): its values go
// to the plot data as numbers (a numeric axis).
TEST(Cli, SweepOfANumericKeyPlotsItsValues) {
  const coop::test_support::TempDir tmp;
  const fs::path dir = tmp.path();
  const Result r =
      run("sweep scenarios/exp_a.yaml --grid experiment.time_limit_s=1,1.5 --trials 1 "
          "-j 2 --no-progress --out " +
          dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;  // 1 s trials time out
  const std::string points = slurp(dir / "plots" / "data" / "sweep_points.csv");
  EXPECT_NE(points.find("success_rate,scenario seed,1.5,1.5,0,"), std::string::npos) << points;
  for (const char* f : {"plots/sweep_success_rate.png", "plots/sweep_success_rate.svg"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
}

}  // namespace
