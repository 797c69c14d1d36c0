// `sting study --slurm` without a cluster: the scripts of a dry run, run by
// bash as Slurm would run them (SLURM_ARRAY_TASK_ID set), give the same
// results.csv as a run on this machine; with stand-in sbatch, squeue and
// scancel programs on PATH (shell scripts that log their arguments), the
// array is submitted before the merge, which depends on the array's id, and
// --resume submits again only the shards missing cases. The real Slurm test
// is tests/cluster/slurm_study.sh.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace sting::test {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = SourcePath("examples/guide/lhs_radii.study.json");

// The local run every cluster path must equal.
std::string LocalResults(const ScratchDir& dir) {
  const CliResult r = RunSting("study '" + kStudy + "' --out local --quiet", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return ReadText(dir.path() / "local" / "results.csv");
}

// A word of a POSIX shell command line, single-quoted: a quote inside
// ends the quoting, is escaped and starts it again.
std::string Quoted(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs shard k of the array script outside Slurm, as its task k would.
CliResult RunTask(const fs::path& out, int k, const fs::path& dir) {
  return RunCommand("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " bash " + Quoted((out / "slurm/array.sbatch").string()),
                    dir);
}

// Stand-ins for sbatch, squeue and scancel in DIR/bin: each appends its
// name and arguments to DIR/calls.txt; sbatch prints "ID;cluster" with IDs
// from 101 on (counted in DIR/ids.txt), or with DIR/refuse present an error
// and exit status 1, or with DIR/garbage present a line without an id and
// exit status 0; squeue prints DIR/queue.txt, or with DIR/squeue_error
// present that text on stderr and exit status 1.
std::string FakeSlurm(const ScratchDir& dir) {
  const fs::path bin = dir.path() / "bin";
  fs::create_directories(bin);
  const std::string calls = (dir.path() / "calls.txt").string();
  const std::string ids = (dir.path() / "ids.txt").string();
  WriteText(bin / "sbatch",
            "#!/bin/sh\necho \"sbatch $*\" >> '" + calls + "'\n"
            "if [ -e '" + (dir.path() / "refuse").string() + "' ]; then\n"
            "  echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1\nfi\n"
            "if [ -e '" + (dir.path() / "garbage").string() + "' ]; then echo 'Submitted batch job'; exit 0; fi\n"
            "echo x >> '" + ids + "'\necho \"$(( $(wc -l < '" + ids + "') + 100 ));cluster\"\n");
  const std::string error = (dir.path() / "squeue_error").string();
  WriteText(bin / "squeue", "#!/bin/sh\necho \"squeue $*\" >> '" + calls + "'\nif [ -e '" + error + "' ]; then cat '" +
                                error + "' >&2; exit 1; fi\ncat '" + (dir.path() / "queue.txt").string() +
                                "' 2> /dev/null\n");
  WriteText(bin / "scancel", "#!/bin/sh\necho \"scancel $*\" >> '" + calls + "'\n");
  for (const char* name : {"sbatch", "squeue", "scancel"})
    fs::permissions(bin / name, fs::perms::owner_all, fs::perm_options::add);
  return "PATH='" + bin.string() + "':$PATH ";
}

TEST(SlurmCli, DryRunScriptsRunTheShardsAndTheMerge) {
  ScratchDir dir;
  const std::string expected = LocalResults(dir);
  // A folder name with a blank, a quote, a '#', a '$' and a '*'.
  const std::string name = "run's #1 $x*";
  const CliResult r = RunSting("study '" + kStudy + "' --slurm --shards 3 --dry-run --out " + Quoted(name) +
                                   " --partition short --time 1:00:00 --cpus-per-task 2 --sbatch-arg=--account=acme",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = fs::canonical(dir.path()) / name;
  const std::string array = ReadText(out / "slurm/array.sbatch");
  const std::string merge = ReadText(out / "slurm/merge.sbatch");
  // The array: 3 tasks, task K runs shard K of 3 into OUT/shards/K, by the
  // absolute paths of the program and the study, with the settings given.
  EXPECT_NE(array.find("\n#SBATCH --array=1-3\n"), std::string::npos) << array;
  EXPECT_NE(array.find("exec " + fs::canonical(STING_BINARY).string() + " study " + kStudy +
                       " --shard \"$SLURM_ARRAY_TASK_ID/3\""),
            std::string::npos)
      << array;
  EXPECT_NE(array.find("--out " + Quoted((out / "shards").string()) + "/\"$SLURM_ARRAY_TASK_ID\""), std::string::npos)
      << array;
  EXPECT_NE(array.find("--jobs \"${SLURM_CPUS_PER_TASK:-0}\" --resume\n"), std::string::npos);
  for (const char* line : {"#SBATCH --partition=short\n", "#SBATCH --time=1:00:00\n", "#SBATCH --account=acme\n"}) {
    EXPECT_NE(array.find(line), std::string::npos) << line;
    EXPECT_NE(merge.find(line), std::string::npos) << line;
  }
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --output=\"" + (out / "slurm/shard-%a.out").string() + "\"\n"), std::string::npos);
  EXPECT_NE(merge.find("--merge " + Quoted((out / "shards").string()) + "/* --out " + Quoted(out.string()) + "\n"),
            std::string::npos)
      << merge;
  // How to submit them: the merge after the array.
  EXPECT_NE(r.out.find("jid=$(sbatch --parsable " + Quoted((out / "slurm/array.sbatch").string()) +
                       " | cut -d';' -f1)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("sbatch --dependency=afterok:$jid " + Quoted((out / "slurm/merge.sbatch").string())),
            std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(ReadText(out / "slurm/jobs.json"))["submissions"], nlohmann::json::array());

  // Run as Slurm runs them, the three tasks then the merge: the local table.
  for (int k = 1; k <= 3; ++k) {
    const CliResult task = RunTask(out, k, dir.path());
    ASSERT_EQ(task.exit_code, 0) << task.err;
  }
  const CliResult merged = RunCommand("bash " + Quoted((out / "slurm/merge.sbatch").string()), dir.path());
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(ReadText(out / "results.csv"), expected);
}

TEST(SlurmCli, SubmitsTheMergeAfterTheArrayAndResumesOnlyTheShardsMissingCases) {
  ScratchDir dir;
  const std::string expected = LocalResults(dir);
  const std::string path = FakeSlurm(dir);
  const fs::path out = fs::canonical(dir.path()) / "out";
  CliResult r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --shards 3 --out out --time 10",
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(dir.path() / "calls.txt"),
            "sbatch --parsable " + (out / "slurm/array.sbatch").string() + "\n" +
                "sbatch --parsable --dependency=afterok:101 " + (out / "slurm/merge.sbatch").string() + "\n");
  EXPECT_NE(r.out.find("array job 101, tasks 1-3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("merge job 102"), std::string::npos);
  nlohmann::json jobs = nlohmann::json::parse(ReadText(out / "slurm/jobs.json"));
  EXPECT_EQ(jobs["shards"], 3);
  EXPECT_EQ(jobs["submissions"][0]["array"], "101");
  EXPECT_EQ(jobs["submissions"][0]["merge"], "102");
  EXPECT_EQ(jobs["submissions"][0]["tasks"], "1-3");

  // Submitted twice without --resume: refused, nothing submitted.
  fs::remove(dir.path() / "calls.txt");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume --slurm"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "calls.txt"));

  // While a task of the array is in the queue, --resume is refused.
  WriteText(dir.path() / "queue.txt", "101|101_2|RUNNING|None\n");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --resume --slurm --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("array job 101 of the earlier submission is still in Slurm's queue"), std::string::npos)
      << r.err;

  // Shards 1 and 3 finished; shard 2 was killed after its first case; the
  // merge waits for ever. The resume cancels it, submits shard 2 alone (with
  // the earlier time limit) and a merge after it.
  for (int k = 1; k <= 3; ++k) ASSERT_EQ(RunTask(out, k, dir.path()).exit_code, 0);
  const std::string shard2 = ReadText(out / "shards/2/cases.jsonl");
  WriteText(out / "shards/2/cases.jsonl", shard2.substr(0, shard2.find('\n') + 1));
  WriteText(dir.path() / "queue.txt", "102|102|PENDING|DependencyNeverSatisfied\n");
  fs::remove(dir.path() / "calls.txt");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --resume --slurm --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("cancelled the earlier merge job 102"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(dir.path() / "calls.txt"),
            "squeue --noheader --states=all --format=%F|%i|%T|%r --jobs=101,102\nscancel 102\n"
            "sbatch --parsable --array=2 " + (out / "slurm/array.sbatch").string() + "\n" +
                "sbatch --parsable --dependency=afterok:103 " + (out / "slurm/merge.sbatch").string() + "\n");
  EXPECT_NE(ReadText(out / "slurm/array.sbatch").find("#SBATCH --time=10\n"), std::string::npos);
  jobs = nlohmann::json::parse(ReadText(out / "slurm/jobs.json"));
  ASSERT_EQ(jobs["submissions"].size(), 2u);
  EXPECT_EQ(jobs["submissions"][1]["tasks"], "2");

  // Task 2 goes on from its case, the merge joins: the local table, each
  // case once; a resume after it has nothing to submit.
  WriteText(dir.path() / "queue.txt", "");
  ASSERT_EQ(RunTask(out, 2, dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(out / "shards/2/cases.jsonl").size(), shard2.size());
  ASSERT_EQ(RunCommand("bash '" + (out / "slurm/merge.sbatch").string() + "'", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(out / "results.csv"), expected);
  fs::remove(dir.path() / "calls.txt");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --resume --slurm --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("nothing to submit"), std::string::npos) << r.out;
  EXPECT_EQ(ReadText(dir.path() / "calls.txt").find("sbatch"), std::string::npos);
}

TEST(SlurmCli, ResumeWaitsForARunningMergeAndSubmitsTheMergeAloneAfterCompleteShards) {
  ScratchDir dir;
  const std::string expected = LocalResults(dir);
  const std::string path = FakeSlurm(dir);
  const fs::path out = fs::canonical(dir.path()) / "out";
  const std::string sting = path + "'" STING_BINARY "' study '" + kStudy + "' ";
  ASSERT_EQ(RunCommand(sting + "--slurm --shards 2 --out out", dir.path()).exit_code, 0);
  for (int k = 1; k <= 2; ++k) ASSERT_EQ(RunTask(out, k, dir.path()).exit_code, 0);

  // A merge that runs, or waits for anything but a failed array, will run:
  // the resume waits for it (and cancels nothing).
  for (const char* line : {"102|102|RUNNING|None\n", "102|102|PENDING|Priority\n"}) {
    WriteText(dir.path() / "queue.txt", line);
    fs::remove(dir.path() / "calls.txt");
    const CliResult r = RunCommand(sting + "--resume --slurm --out out", dir.path());
    EXPECT_EQ(r.exit_code, 2) << line;
    EXPECT_NE(r.err.find("merge job 102 of the earlier submission is still in Slurm's queue"), std::string::npos)
        << r.err;
    EXPECT_EQ(ReadText(dir.path() / "calls.txt").find("scancel"), std::string::npos);
  }
  // Finished jobs that squeue still lists, or ids it no longer knows, are
  // no obstacle; squeue failing otherwise is an error with its message.
  WriteText(dir.path() / "queue.txt", "101|101_1|COMPLETED|None\n101|101_2|CANCELLED|None\n102|102|CANCELLED|None\n");
  CliResult r = RunCommand(sting + "--resume --slurm --dry-run --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  sbatch " + (out / "slurm/merge.sbatch").string() + "\n"), std::string::npos) << r.out;
  WriteText(dir.path() / "squeue_error", "squeue: error: Unable to contact slurm controller");
  r = RunCommand(sting + "--resume --slurm --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("squeue failed (exit status 1): squeue: error: Unable to contact slurm controller"),
            std::string::npos)
      << r.err;
  WriteText(dir.path() / "squeue_error", "slurm_load_jobs error: Invalid job id specified");
  fs::remove(dir.path() / "calls.txt");
  r = RunCommand(sting + "--resume --slurm --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  fs::remove(dir.path() / "squeue_error");
  // Every shard is complete: the merge alone, with no dependency.
  EXPECT_NE(ReadText(dir.path() / "calls.txt").find("\nsbatch --parsable " + (out / "slurm/merge.sbatch").string() + "\n"),
            std::string::npos)
      << ReadText(dir.path() / "calls.txt");
  EXPECT_EQ(ReadText(dir.path() / "calls.txt").find("array.sbatch"), std::string::npos);
  EXPECT_NE(r.out.find("merge job 103"), std::string::npos) << r.out;

  WriteText(dir.path() / "queue.txt", "103|103|COMPLETED|None\n");
  ASSERT_EQ(RunCommand("bash '" + (out / "slurm/merge.sbatch").string() + "'", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(out / "results.csv"), expected);
  // With the merge done, the shards may go: nothing to submit.
  fs::remove_all(out / "shards");
  r = RunCommand(sting + "--resume --slurm --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("nothing to submit"), std::string::npos) << r.out;

  // A jobs.json whose job id is no id: exit 2 naming it.
  nlohmann::json jobs = nlohmann::json::parse(ReadText(out / "slurm/jobs.json"));
  jobs["submissions"][0]["array"] = 5;
  WriteText(out / "slurm/jobs.json", jobs.dump());
  fs::remove(out / "cases.jsonl");
  r = RunCommand(sting + "--resume --slurm --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("jobs.json: /submissions/0/array: not a job id"), std::string::npos) << r.err;
}

TEST(SlurmCli, SbatchRefusedOrMissingIsExit2WithItsMessage) {
  ScratchDir dir;
  const std::string path = FakeSlurm(dir);
  WriteText(dir.path() / "refuse", "");
  CliResult r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --partition nope --out out",
                           dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch refused the job array (exit status 1): sbatch: error: invalid partition specified: nope"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "the folder made for the submission stays";

  r = RunCommand("PATH=/nonexistent '" STING_BINARY "' study '" + kStudy + "' --slurm --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch is not on PATH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));

  // Refused into a folder a dry run wrote: the folder stays as it was.
  ASSERT_EQ(RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --dry-run --out dry", dir.path()).exit_code, 0);
  const std::string jobs = ReadText(dir.path() / "dry/slurm/jobs.json");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --partition nope --out dry", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(ReadText(dir.path() / "dry/slurm/jobs.json"), jobs) << "the refused settings were recorded";
  fs::remove(dir.path() / "refuse");

  // sbatch accepting but printing no id: exit 2, and the folder is kept
  // (the job may be in the queue).
  WriteText(dir.path() / "garbage", "");
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --out kept", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch accepted the job array but printed no job id ('Submitted batch job')"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "kept/slurm/array.sbatch"));
}

TEST(SlurmCli, RefusesWhatCannotBeSubmittedAndWritesNothing) {
  ScratchDir dir;
  const std::string path = FakeSlurm(dir);
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--slurm --shards 30", "the study has 20 cases, so at most 20 shards"},
      {"--slurm --time soon", "'soon' is not a time limit"},
      {"--slurm --sbatch-arg=account", "'account' is not one sbatch option"},
      {"--slurm --partition 'a b'", "'a b' is not a partition name"},
      {"--shards 3", "--shards requires --slurm"},
      {"--dry-run", "--dry-run requires --slurm"},
      {"--slurm --jobs 2", "--jobs excludes --slurm"},
      {"--slurm --shard 1/2", "--shard excludes --slurm"},
      {"--slurm --merge x", "--merge excludes --slurm"},
      {"--resume --slurm", "no such file: the folder holds no submission"},
      {"--slurm --sbatch-arg=--array=1-5", "the scripts set the array"},
      {"--slurm --sbatch-arg=-o/tmp/x", "the scripts set the array"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --out out " + c.args, dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << c.args;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "calls.txt"));
  // A folder holding something else, or a path Slurm cannot carry.
  fs::create_directories(dir.path() / "busy");
  WriteText(dir.path() / "busy/notes.txt", "mine");
  CliResult r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --out busy", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds 'notes.txt'"), std::string::npos) << r.err;
  r = RunCommand(path + "'" STING_BINARY "' study '" + kStudy + "' --slurm --out '50%'", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'%'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "calls.txt"));
}

}  // namespace
}  // namespace sting::test
