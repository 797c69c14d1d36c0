// A study on a Slurm cluster (`sting study STUDY --slurm`): one job array
// whose task K runs shard K of N into OUT/shards/K, and a merge job that
// waits for the whole array (afterok) and joins the shards into OUT. The
// scripts name the program, the study and the folders by absolute path, so
// a task runs alike on any node that mounts the same file system. Each
// task runs with --resume, so a task submitted again after a time limit, a
// node failure or a scancel goes on from the cases its shard already holds.
//
// OUT holds, besides what the merge writes (study.json, cases.jsonl,
// results.csv, results.json):
//   slurm/array.sbatch, slurm/merge.sbatch  the scripts, as submitted
//   slurm/jobs.json                         the shard count, the settings
//                                           and every submission's job ids
//   slurm/shard-K.out, slurm/merge.out      the jobs' logs (appended to)
//   shards/K/                               shard K's study folder
#pragma once

#include <string>
#include <vector>

#include "sting/model/study.h"

namespace sting {

// What the scripts hold beyond the study: the sbatch settings.
struct SlurmSettings {
  std::string partition;  // "" the cluster's default
  std::string time;       // a time limit in Slurm's notation, "" the partition's
  int cpus_per_task = 0;  // 0 the cluster's default (one CPU)
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, each one option
  std::string plot_dir;   // the merge's --plot folder, absolute; "" none
};

struct SlurmOptions {
  std::string program;   // the sting program, an absolute path
  std::string study;     // the study file, an absolute path
  std::string out_dir;   // OUT, an absolute path
  int shards = 0;        // 0: min(cases, kDefaultSlurmShards); on --resume, the submitted count
  SlurmSettings settings;
  bool resume = false;   // submit again the shards missing cases (and the merge)
  bool dry_run = false;  // write the scripts, submit nothing
};

inline constexpr int kDefaultSlurmShards = 10;

struct SlurmScripts {
  std::string array, merge;
};

// The two batch scripts of a study of `shards` shards (no file is read).
SlurmScripts SlurmScriptsFor(const Study& study, const SlurmOptions& options, int shards);

// "1-3,5,7-8": shard numbers (sorted) in the notation of sbatch --array.
std::string ArrayRanges(const std::vector<int>& shards);

struct SlurmSubmission {
  int shards = 0;
  std::vector<int> tasks;       // the shards submitted now (all on a first submission)
  // --resume: each shard submitted again with the cases it holds and has.
  struct Progress {
    int shard = 0;
    long have = 0, cases = 0;
  };
  std::vector<Progress> missing;
  std::string array_job, merge_job;  // the job ids, "" when not submitted
  std::string array_script, merge_script;
  std::vector<std::string> commands;  // a dry run's: the sbatch commands that submit the scripts
  std::vector<std::string> notes;     // e.g. an earlier merge job cancelled
  bool complete = false;  // --resume: every case is merged already; nothing submitted
};

// Writes the scripts into OUT/slurm and submits them (SlurmOptions). The
// folder OUT must be new, empty, or hold only what a dry run of this study
// wrote; with --resume, a folder an earlier submission wrote, whose array
// has no task left in Slurm's queue (its merge job, if still pending, is
// cancelled). Bad input, a folder in the way or an sbatch that fails or is
// missing is an InputError (the sbatch message in it).
SlurmSubmission SubmitStudyToSlurm(const Study& study, const SlurmOptions& options);

}  // namespace sting
