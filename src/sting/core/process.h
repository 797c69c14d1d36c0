// Other programs run from sting: gnuplot for the plots, Slurm's sbatch,
// squeue and scancel for a study on a cluster. A program is started
// directly (posix_spawn, no shell between), its output read back.
#pragma once

#include <string>
#include <vector>

namespace sting {

// The executable `name` in the folders of PATH, "" if there is none. A name
// holding a slash is taken as it is (if executable).
std::string FindProgram(const std::string& name);

struct ProcessResult {
  bool started = false;  // false: the program could not be run (`error` says why)
  int status = -1;       // the exit status; 128 + N when killed by signal N
  std::string out, err;  // what it wrote to standard output and error
  std::string error;     // why it could not be started
};

// Runs argv[0] (looked up in PATH) with the arguments argv[1..], standard
// input from /dev/null, and waits for it. With `capture`, its standard
// output and error are returned; without, they are discarded. It gets this
// process's environment without the variables whose names start with one
// of `unset_prefixes` (SQUEUE_ to keep a user's squeue defaults out), and
// every signal unblocked.
ProcessResult RunProgram(const std::vector<std::string>& argv, bool capture = true,
                         const std::vector<std::string>& unset_prefixes = {});

// `s` as one word of a POSIX shell: in single quotes, a quote inside
// written '\''. Words of letters, digits and -_./:=@%+, are left bare.
std::string ShellQuote(const std::string& s);

}  // namespace sting
