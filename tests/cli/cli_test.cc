// The command line: help and its agreement with docs/commands.md, exit
// codes, the documented JSON keys, atomic
// outputs, outputs that are devices, FIFOs or links, and outputs checked
// before the run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <nlohmann/json.hpp>
#include <cmath>
#include <filesystem>
#include <vector>
#include <map>
#include <sstream>
#include <thread>

#include "cli_support.h"

namespace sting::test {
namespace {

TEST(Cli, HelpAndUsage) {
  ScratchDir dir;
  for (const char* cmd : {"--help", "check --help", "static --help", "influence --help"}) {
    const CliResult r = RunSting(cmd, dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
  EXPECT_EQ(RunSting("", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("frobnicate x.json", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static --bogus x.json", dir.path()).exit_code, 2);
  const CliResult missing = RunSting("static nowhere.json", dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nowhere.json"), std::string::npos);
}

// Every command `sting --help` lists has its page docs/commands/NAME.md,
// linked from docs/commands.md, and that page names every option the
// command's own --help lists.
TEST(Cli, EveryCommandAndOptionIsDocumented) {
  ScratchDir dir;
  const std::string index = ReadText(SourcePath("docs/commands.md"));
  const CliResult top = RunSting("--help", dir.path());
  ASSERT_EQ(top.exit_code, 0);
  std::istringstream lines(top.out.substr(top.out.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  int commands = 0;
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    ++commands;
    if (name == "schema") continue;  // no input, no options: docs/problem-file.md
    const std::string page = "docs/commands/" + name + ".md";
    EXPECT_NE(index.find("](commands/" + name + ".md)"), std::string::npos)
        << "docs/commands.md does not link " << page;
    const std::string section = ReadText(SourcePath(page));
    ASSERT_EQ(section.rfind("# `sting " + name + " ", 0), 0u) << page << " does not start with its synopsis";
    const CliResult help = RunSting(name + " --help", dir.path());
    ASSERT_EQ(help.exit_code, 0) << name;
    std::istringstream options(help.out.substr(help.out.find("Options:")));
    int listed = 0;
    while (std::getline(options, line)) {
      const std::size_t dash = line.find("--");
      if (line.rfind("  ", 0) != 0 || dash == std::string::npos || dash > 6) continue;
      const std::string option = line.substr(dash, line.find(' ', dash) - dash);
      if (option == "--help") continue;
      ++listed;
      bool found = false;  // as a whole word: --q is not --q-max
      for (std::size_t at = section.find(option); at != std::string::npos && !found;
           at = section.find(option, at + 1)) {
        const char next = at + option.size() < section.size() ? section[at + option.size()] : ' ';
        found = !std::isalnum(static_cast<unsigned char>(next)) && next != '-' && next != '_';
      }
      EXPECT_TRUE(found) << "sting " << name << " " << option << " is not in " << page;
    }
    EXPECT_GT(listed, 0) << name;
  }
  EXPECT_EQ(commands, 13);
}

// `sting schema` prints the problem file's schema, `sting schema study` the
// study file's, each the shipped file byte for byte (the schema_shipped
// check validates them against the 2020-12 meta-schema); another name is a
// usage error.
TEST(Cli, SchemaPrintsTheShippedSchemas) {
  ScratchDir dir;
  const CliResult problem = RunSting("schema", dir.path());
  EXPECT_EQ(problem.exit_code, 0) << problem.err;
  EXPECT_EQ(problem.out, ReadText(SourcePath("docs/schema/problem.schema.json")));
  const CliResult study = RunSting("schema study", dir.path());
  EXPECT_EQ(study.exit_code, 0) << study.err;
  EXPECT_EQ(study.out, ReadText(SourcePath("docs/schema/study.schema.json")));
  EXPECT_EQ(nlohmann::json::parse(problem.out)["$schema"], "https://json-schema.org/draft/2020-12/schema");
  const CliResult bad = RunSting("schema material", dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("material"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty());
}

// --version names the CMake project's version and the commit; every JSON
// result carries "program" with them and the SHA-256 of the input's bytes,
// checked against coreutils' sha256sum (an independent implementation).
TEST(Cli, VersionAndProvenance) {
  ScratchDir dir;
  const CliResult v = RunSting("--version", dir.path());
  ASSERT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind(std::string("sting ") + STING_PROJECT_VERSION + " (", 0), 0u) << v.out;
  const std::string problem = SourcePath("problems/hirt_composite.json");
  const std::string sum = (dir.path() / "sum.txt").string();
  ASSERT_EQ(std::system(("sha256sum '" + problem + "' > '" + sum + "'").c_str()), 0);
  const std::string expected = ReadText(sum).substr(0, 64);
  for (const char* command : {"check", "static", "modes"}) {
    const CliResult r = RunSting(std::string(command) + " '" + problem + "' --json out.json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << command << r.err;
    const auto j = nlohmann::json::parse(ReadText(dir.path() / "out.json"));
    const auto& program = j.at("program");
    EXPECT_EQ(program.at("name"), "sting");
    EXPECT_EQ(program.at("version"), STING_PROJECT_VERSION);
    EXPECT_EQ(v.out, "sting " STING_PROJECT_VERSION " (" + program.at("commit").get<std::string>() + ")\n")
        << command;
    EXPECT_EQ(program.at("problem_sha256"), expected) << command;
  }
  // weibull's input is its strengths CSV.
  const std::string csv = SourcePath("problems/carbide_flexure_illustrative.csv");
  ASSERT_EQ(std::system(("sha256sum '" + csv + "' > '" + sum + "'").c_str()), 0);
  const CliResult w = RunSting("weibull '" + csv + "' --unit ksi --replicates 1000 --json out.json", dir.path());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir.path() / "out.json")).at("program").at("problem_sha256"),
            ReadText(sum).substr(0, 64));
}

TEST(Cli, StaticJsonHasTheContractKeys) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/hirt_composite.json") +
                                   "' --json out.json --csv out.csv --stations 10,20.5",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j.at("units").at("length"), "in");
  for (const char* k : {"length", "mass", "weight"}) EXPECT_TRUE(j.at("sting").contains(k));
  const auto& c = j.at("load_cases").at(0);
  for (const char* k : {"name", "tip", "max_stress", "min_margin", "stations"}) EXPECT_TRUE(c.contains(k)) << k;
  EXPECT_TRUE(c.at("tip").contains("deflection"));
  EXPECT_TRUE(c.at("tip").contains("rotation_deg"));
  for (const char* k : {"value", "x", "material", "allowable", "margin"}) EXPECT_TRUE(c.at("max_stress").contains(k));
  for (const char* k : {"value", "x", "material"}) EXPECT_TRUE(c.at("min_margin").contains(k));
  bool has10 = false, has20 = false;
  for (const auto& s : c.at("stations")) {
    for (const char* k : {"x", "deflection", "rotation_deg", "moment", "stress", "strain"}) EXPECT_TRUE(s.contains(k));
    has10 |= s.at("x") == 10.0;
    has20 |= s.at("x") == 20.5;
  }
  EXPECT_TRUE(has10 && has20);
  EXPECT_TRUE(j.at("rayleigh").contains("frequency_hz"));
  EXPECT_TRUE(j.at("rayleigh").contains("frequency_hz_without_masses"));
  const std::string csv = ReadText(dir.path() / "out.csv");
  EXPECT_EQ(csv.rfind("case,x_in,deflection_in,rotation_deg", 0), 0u);
  EXPECT_NE(r.out.find("tip deflection"), std::string::npos);
}

TEST(Cli, InfluenceJsonHasTheContractKeys) {
  ScratchDir dir;
  const CliResult r = RunSting("influence '" + SourcePath("problems/hirt_composite.json") + "' --json -", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto n = j.at("stations").size();
  EXPECT_EQ(n, 15u);
  EXPECT_EQ(j.at("C").size(), 2 * n);
  EXPECT_EQ(j.at("C").at(0).size(), 2 * n);
  EXPECT_EQ(j.at("K").size(), 2 * n);
  EXPECT_LE(j.at("symmetry_error").get<double>(), 1e-12);
  EXPECT_LE(j.at("identity_error").get<double>(), 1e-9);
  // Stations of the lumps increase; the model is lump 1 at x = 0.
  EXPECT_EQ(j.at("stations").at(0), 0.0);
}

TEST(Cli, InfluenceAtChosenStationsInTheirOrder) {
  ScratchDir dir;
  const CliResult r = RunSting("influence '" + SourcePath("problems/uniform_steel.json") +
                                   "' --stations 50,0,25 --json -", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stations"), nlohmann::json({50.0, 0.0, 25.0}));
  // CTF at the tip of the uniform cantilever: L^3 / 3EI (in/lbf).
  const double EI = 30e6 * 3.14159265358979323846 * 16 / 4;
  EXPECT_NEAR(j.at("C").at(1).at(1).get<double>() / (1e6 / (3 * EI)), 1.0, 1e-12);
  const CliResult dup = RunSting("influence '" + SourcePath("problems/uniform_steel.json") +
                                     "' --stations 50,50", dir.path());
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_NE(dup.err.find("--stations"), std::string::npos);
}

TEST(Cli, CheckSummarises) {
  ScratchDir dir;
  const CliResult r = RunSting("check '" + SourcePath("problems/hirt_composite.json") + "' --json c.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("carbide"), std::string::npos);
  EXPECT_NE(r.out.find("OK"), std::string::npos);
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "c.json"));
  EXPECT_EQ(j.at("sting").at("sections").size(), 3u);
  EXPECT_EQ(j.at("lumps").size(), 15u);
}

TEST(Cli, UnwritableOutputFailsCleanly) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/uniform_steel.json") +
                                   "' --json no/such/dir/out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no/such/dir/out.json"), std::string::npos);
  const CliResult same = RunSting("static '" + SourcePath("problems/uniform_steel.json") +
                                      "' --json a.json --csv a.json", dir.path());
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.json"));
}

TEST(Cli, AFailedRunLeavesNoOutputAtAll) {
  ScratchDir dir;
  const std::string problem = "'" + SourcePath("problems/uniform_steel.json") + "'";
  const CliResult r = RunSting("static " + problem + " --json out.json --csv no/such/dir/x.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  const CliResult alias = RunSting("static " + problem + " --json same.json --csv ./same.json", dir.path());
  EXPECT_EQ(alias.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "same.json"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

std::string UniformSteel() { return "'" + SourcePath("problems/uniform_steel.json") + "'"; }

// The document `static` writes for the uniform sting, to a regular file.
std::string StaticDocument(const ScratchDir& dir) {
  EXPECT_EQ(RunSting("static " + UniformSteel() + " --json reference.json", dir.path()).exit_code, 0);
  return ReadText(dir.path() / "reference.json");
}

struct stat StatOf(const std::filesystem::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st;
}

bool NoTemporaries(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

// The CI runs as root, where a rename over /dev/null succeeds: there this is
// the real test (as another user the rename is refused anyway). A copy of
// the null device in the scratch folder (root only) shows the same away
// from /dev.
TEST(CliOutputs, DevNullStaysACharacterDevice) {
  ScratchDir dir;
  const struct stat before = StatOf("/dev/null");
  ASSERT_TRUE(S_ISCHR(before.st_mode));
  const CliResult r = RunSting("static " + UniformSteel() + " --json /dev/null --csv /dev/null", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const struct stat after = StatOf("/dev/null");
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(after.st_rdev, before.st_rdev);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_TRUE(NoTemporaries("/dev"));
  if (::geteuid() != 0) GTEST_SKIP() << "not root: no device node can be made in the scratch folder";
  const auto null = dir.path() / "null";
  ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, before.st_rdev), 0) << std::strerror(errno);
  const CliResult copy = RunSting("static " + UniformSteel() + " --json null", dir.path());
  EXPECT_EQ(copy.exit_code, 0) << copy.err;
  EXPECT_TRUE(S_ISCHR(StatOf(null).st_mode));
  EXPECT_EQ(StatOf(null).st_rdev, before.st_rdev);
}

// /dev/stderr names the open descriptor 2 (here a file the test reads): the
// document goes there, through the descriptor, and the link stays.
TEST(CliOutputs, DevStderrIsTheOpenDescriptor) {
  ScratchDir dir;
  const std::string expected = StaticDocument(dir);
  ASSERT_TRUE(std::filesystem::is_symlink("/dev/stderr"));
  const CliResult r = RunSting("static " + UniformSteel() + " --json /dev/stderr", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, expected);
  EXPECT_TRUE(std::filesystem::is_symlink("/dev/stderr"));
  EXPECT_TRUE(NoTemporaries("/dev"));
}

// A FIFO is written, not replaced: its reader gets the whole document.
TEST(CliOutputs, AFifoReaderReceivesTheWholeDocument) {
  ScratchDir dir;
  const std::string expected = StaticDocument(dir);
  const auto fifo = dir.path() / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  // The reader opens without waiting for a writer and reads until the
  // program has ended and the FIFO is drained.
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  std::atomic<bool> ended{false};
  std::string received;
  std::thread reader([&] {
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n > 0) {
        received.append(buffer, static_cast<std::size_t>(n));
      } else if (ended) {
        if (n == 0 || errno != EINTR) break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  });
  const CliResult r = RunSting("static " + UniformSteel() + " --json fifo", dir.path());
  ended = true;
  reader.join();
  ::close(fd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISFIFO(StatOf(fifo).st_mode));
  EXPECT_EQ(received, expected);
}

// A link is followed: its target gets the content, keeping its permissions,
// and the link stays a link (a link to a file not yet there makes it).
TEST(CliOutputs, ASymbolicLinkKeepsBeingALinkAndItsTargetIsUpdated) {
  ScratchDir dir;
  const std::string expected = StaticDocument(dir);
  std::filesystem::create_directory(dir.path() / "results");
  WriteText(dir.path() / "results/out.json", "old");
  ::chmod((dir.path() / "results/out.json").c_str(), 0640);
  std::filesystem::create_symlink("results/out.json", dir.path() / "link.json");
  std::filesystem::create_symlink("results/new.csv", dir.path() / "dangling.csv");
  const CliResult r = RunSting("static " + UniformSteel() + " --json link.json --csv dangling.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path() / "link.json"));
  EXPECT_EQ(std::filesystem::read_symlink(dir.path() / "link.json"), "results/out.json");
  EXPECT_EQ(ReadText(dir.path() / "results/out.json"), expected);
  EXPECT_EQ(StatOf(dir.path() / "results/out.json").st_mode & 0777, 0640u);
  EXPECT_TRUE(std::filesystem::is_symlink(dir.path() / "dangling.csv"));
  EXPECT_EQ(ReadText(dir.path() / "results/new.csv").rfind("case,x_in", 0), 0u);
  EXPECT_TRUE(NoTemporaries(dir.path()) && NoTemporaries(dir.path() / "results"));
}

// A name of 255 bytes, the longest a folder entry may have, is written (its
// temporary is a shorter name); one of 256 is refused before the run.
TEST(CliOutputs, AFileNameOf255CharactersWorks) {
  ScratchDir dir;
  const std::string expected = StaticDocument(dir);
  const std::string name = std::string(250, 'n') + ".json";
  ASSERT_EQ(name.size(), 255u);
  const CliResult r = RunSting("static " + UniformSteel() + " --json " + name, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(dir.path() / name), expected);
  EXPECT_TRUE(NoTemporaries(dir.path()));
  const CliResult longer = RunSting("static " + UniformSteel() + " --json x" + name, dir.path());
  EXPECT_EQ(longer.exit_code, 2);
  EXPECT_NE(longer.err.find("File name too long"), std::string::npos) << longer.err;
}

// /dev/full takes no byte: the error says so, exit 2, and the regular file
// of the same run is not written either.
TEST(CliOutputs, DevFullFailsWithAClearMessage) {
  ScratchDir dir;
  const CliResult r = RunSting("static " + UniformSteel() + " --json /dev/full --csv out.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: /dev/full: cannot write: No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.csv"));
  EXPECT_TRUE(S_ISCHR(StatOf("/dev/full").st_mode));
  EXPECT_TRUE(NoTemporaries(dir.path()));
}

// An output that is one of the inputs, however it is spelt, is refused
// before anything runs, and the input is unchanged.
TEST(CliOutputs, AnOutputThatIsAnInputIsRefused) {
  ScratchDir dir;
  const std::string problem = ReadText(SourcePath("problems/uniform_steel.json"));
  WriteText(dir.path() / "p.json", problem);
  std::filesystem::create_directory(dir.path() / "sub");
  std::filesystem::create_hard_link(dir.path() / "p.json", dir.path() / "hard.json");
  std::filesystem::create_symlink("p.json", dir.path() / "soft.json");
  for (const std::string& output : std::vector<std::string>{"--json p.json", "--csv sub/../p.json", "--json ./p.json", "--json hard.json", "--csv soft.json",
        "--json " + (dir.path() / "p.json").string()}) {
    const CliResult r = RunSting("static p.json " + output, dir.path());
    EXPECT_EQ(r.exit_code, 2) << output;
    EXPECT_NE(r.err.find("choose another output"), std::string::npos) << output << ": " << r.err;
    EXPECT_NE(r.err.find(output.substr(0, output.find(' '))), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(dir.path() / "p.json"), problem) << output;
  }
  // A material library and a trace the problem reads are inputs too.
  nlohmann::json p = nlohmann::json::parse(problem);
  p["materials"] = {{"library", "lib.json"}};
  WriteText(dir.path() / "lib.json", ReadText(SourcePath("materials/standard.json")));
  WriteText(dir.path() / "q.csv", "t,q\n0,0\n1,2\n");
  p["aerodynamics"] = {{"flow", {{"q", {{"type", "csv"}, {"file", "q.csv"}}}, {"V", "750 ft/s"}}}};
  WriteText(dir.path() / "refs.json", p.dump());
  ASSERT_EQ(RunSting("check refs.json", dir.path()).exit_code, 0);
  for (const char* output : {"--json lib.json", "--json q.csv"}) {
    const std::string before = ReadText(dir.path() / (std::string(output).substr(7)));
    const CliResult r = RunSting(std::string("check refs.json ") + output, dir.path());
    EXPECT_EQ(r.exit_code, 2) << output;
    EXPECT_NE(r.err.find("is an input of this run"), std::string::npos) << r.err;
    EXPECT_EQ(ReadText(dir.path() / (std::string(output).substr(7))), before);
  }
}

// Every output place is checked before the run: a plot folder that cannot
// be made (its parent missing, or a file in its way) stops modes, simulate,
// optimize and identify before any result is computed or written.
TEST(CliOutputs, APlotFolderThatCannotBeMadeStopsTheRunBeforeAnyOutput) {
  ScratchDir dir;
  WriteText(dir.path() / "a_file", "x");
  const std::vector<std::string> runs = {
      "modes " + UniformSteel() + " --count 2",
      "simulate '" + SourcePath("problems/hirt_steel.json") + "' --t-end 0.05 --csv out.csv",
      "optimize '" + SourcePath("problems/hirt_sizing.json") + "' --out-problem design.json",
      "identify '" + SourcePath("problems/tunnel_f_identify.json") + "' --out-problem fitted.json"};
  for (const std::string& run : runs)
    for (const char* plot : {"no/plots", "a_file", "a_file/plots"}) {
      const auto start = std::chrono::steady_clock::now();
      const CliResult r = RunSting(run + " --json out.json --plot " + plot, dir.path());
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      EXPECT_EQ(r.exit_code, 2) << run << " --plot " << plot;
      EXPECT_NE(r.err.find(std::string("error: --plot: ") + plot + ": "), std::string::npos) << r.err;
      EXPECT_LT(seconds, 5.0) << run;
      for (const char* file : {"out.json", "out.csv", "design.json", "fitted.json"})
        EXPECT_FALSE(std::filesystem::exists(dir.path() / file)) << run << ": " << file;
      EXPECT_FALSE(std::filesystem::exists(dir.path() / "no"));
    }
  // A plot folder inside one that exists is made.
  const CliResult made = RunSting("modes " + UniformSteel() + " --count 2 --plot plots", dir.path());
  EXPECT_EQ(made.exit_code, 0) << made.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "plots/mode_shapes.csv"));
}

TEST(Cli, AMassOnTheClampedRootIsNoLump) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", R"({"units": "US",
      "sting": {"sections": [{"length": 100, "r_start": 2, "r_end": 2, "material": "steel"}]},
      "masses": [{"name": "model", "x": 0, "weight": 100}, {"name": "clamp", "x": 100, "weight": 50}]})");
  for (const char* cmd : {"check", "static", "influence"}) {
    const CliResult r = RunSting(std::string(cmd) + " p.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }
}

TEST(Cli, WorksFromAnyFolderWithTheBuiltInLibrary) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", R"({"units": "SI", "sting": {"sections": [
      {"length": 1, "r_start": 0.02, "r_end": 0.03, "material": "tungsten"}]}})");
  const CliResult r = RunSting("static p.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("self weight"), std::string::npos);
}

// The governing stations are always in the static table and its JSON: on
// the tapered sting the largest stress lies inside the section (x = 0.898 m,
// neither a section end nor a load point).
TEST(Cli, StaticAlwaysReportsTheGoverningStation) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/tapered_hollow.json") + "' --json out.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "out.json"));
  for (const auto& c : j.at("load_cases")) {
    for (const char* extreme : {"max_stress", "min_margin"}) {
      const double x = c.at(extreme).at("x").get<double>();
      bool found = false;
      for (const auto& st : c.at("stations")) found |= std::fabs(st.at("x").get<double>() - x) <= 1e-12 * 1.5;
      EXPECT_TRUE(found) << c.at("name") << " " << extreme << " at " << x;
    }
  }
  const auto& tip = j.at("load_cases").at(0);
  EXPECT_GT(tip.at("max_stress").at("x").get<double>(), 0.5);
  EXPECT_LT(tip.at("max_stress").at("x").get<double>(), 1.0);
  EXPECT_NE(r.out.find("<- max stress, min margin"), std::string::npos) << r.out;
}

// static --plot DIR: deflection, moment and stress along the sting, a line
// per load case; the stress plot carries the allowable, and each case's
// legend its governing margin.
TEST(Cli, StaticPlotDrawsTheStingUnderLoad) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/hirt_composite.json") + "' --plot plots", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"static_deflection", "static_moment", "static_stress"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "plots" / (std::string(name) + ".csv"))) << name;
  const std::string stress = ReadText(dir.path() / "plots/static_stress.csv");
  EXPECT_NE(stress.find("\"condition 7 (min margin +0.016 at x = 48.5 in, carbide)\""), std::string::npos);
  EXPECT_NE(stress.find("\"allowable (yield / safety factor)\""), std::string::npos);
}

// The shared flags, spelled one way across the commands that take them.
TEST(Cli, SharedFlagsAreSpelledOneWay) {
  ScratchDir dir;
  const std::map<std::string, std::vector<std::string>> shared = {
      {"static", {"--json FILE", "--csv FILE", "--plot DIR"}},
      {"divergence", {"--json FILE", "--csv FILE", "--plot DIR"}},
      {"modes", {"--json FILE", "--csv FILE", "--plot DIR", "--tolerance"}},
      {"simulate", {"--json FILE", "--csv FILE", "--plot DIR", "--quiet", "--progress", "--tolerance NUMBER"}},
      {"optimize", {"--json FILE", "--plot DIR", "--jobs N", "--starts N", "--quiet", "--progress"}},
      {"identify", {"--json FILE", "--plot DIR", "--jobs N", "--starts N", "--quiet", "--progress"}},
      {"study", {"--plot DIR", "--jobs N", "--quiet", "--progress"}},
  };
  for (const auto& [command, flags] : shared) {
    const CliResult help = RunSting(command + " --help", dir.path());
    ASSERT_EQ(help.exit_code, 0) << command;
    for (const std::string& flag : flags) EXPECT_NE(help.out.find("  " + flag), std::string::npos) << command << " " << flag;
    // No metavar TEXT where a file, a folder or a number is meant.
    EXPECT_EQ(help.out.find("TEXT"), std::string::npos) << command << "\n" << help.out;
  }
}

// The old spellings --threads and --multistart N still work for a version,
// with a warning: the same design as --jobs and --starts N + 1.
TEST(Cli, DeprecatedSpellingsWarnAndGiveTheSameResult) {
  ScratchDir dir;
  const std::string sizing = "optimize '" + SourcePath("problems/hirt_sizing.json") + "'";
  const CliResult now = RunSting(sizing + " --jobs 1 --starts 2 --json new.json", dir.path());
  const CliResult old = RunSting(sizing + " --threads 1 --multistart 1 --json old.json", dir.path());
  ASSERT_EQ(now.exit_code, 0) << now.err;
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(now.err.find("deprecated"), std::string::npos) << now.err;
  EXPECT_NE(old.err.find("warning: --threads is deprecated and goes in version 0.3: use --jobs"), std::string::npos);
  EXPECT_NE(old.err.find("warning: --multistart is deprecated"), std::string::npos) << old.err;
  auto a = nlohmann::json::parse(ReadText(dir.path() / "new.json"));
  auto b = nlohmann::json::parse(ReadText(dir.path() / "old.json"));
  EXPECT_EQ(a.at("solver").at("multistart"), 1);
  for (auto* v : {&a, &b}) {
    v->erase("seconds");
    v->erase("program");
  }
  EXPECT_EQ(a, b);
  // Every candidate carries its physical objective terms and their scale.
  for (const auto& c : a.at("candidates")) {
    ASSERT_EQ(c.at("objective_terms").size(), 1u);
    const auto& t = c.at("objective_terms").at(0);
    EXPECT_EQ(t.at("type"), "tip_rotation");
    EXPECT_NEAR(c.at("objective").get<double>(), t.at("value").get<double>() / t.at("scale").get<double>(), 1e-12);
  }
}

// Progress goes to stderr with --progress (a line in a log after 1 s),
// never with --quiet, and --quiet leaves out the table; the JSON is the
// same either way.
TEST(Cli, ProgressAndQuiet) {
  ScratchDir dir;
  const std::string run = "simulate '" + SourcePath("problems/hirt_composite.json") + "' --t-end 8";
  const CliResult loud = RunSting(run + " --progress --json a.json", dir.path());
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_NE(loud.err.find("simulate: t = "), std::string::npos) << loud.err;
  const CliResult quiet = RunSting(run + " --quiet --json b.json", dir.path());
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("simulate: t = "), std::string::npos) << quiet.err;
  const CliResult table = RunSting(run + " --quiet", dir.path());
  EXPECT_EQ(table.out, "");
  // Not a terminal, no --progress: no progress line.
  const CliResult plain = RunSting(run, dir.path());
  EXPECT_EQ(plain.err.find("simulate: t = "), std::string::npos) << plain.err;
  EXPECT_NE(plain.out.find("theta_1"), std::string::npos);
  // The full model's step is held by its top lumped mode: the note names the reduction.
  EXPECT_NE(plain.err.find("simulation.reduction"), std::string::npos) << plain.err;
  auto a = nlohmann::json::parse(ReadText(dir.path() / "a.json"));
  auto b = nlohmann::json::parse(ReadText(dir.path() / "b.json"));
  a.erase("program");
  b.erase("program");
  EXPECT_EQ(a, b);
  EXPECT_EQ(RunSting(run + " --quiet --progress", dir.path()).exit_code, 2);
}

// Display units: --units or the problem's output_units change what the
// results are shown in, never the answer: the same run's numbers divided
// by the unit's factor, the units block naming them, the dynamic pressure
// in its own unit; a written problem file stays in the file's units.
TEST(Cli, DisplayUnitsChangeTheUnitsNotTheAnswer) {
  ScratchDir dir;
  const std::string composite = "'" + SourcePath("problems/hirt_composite.json") + "'";
  auto run = [&](const std::string& args) {
    const CliResult r = RunSting(args + " --json out.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(ReadText(dir.path() / "out.json"));
  };
  const auto us = run("static " + composite);
  const auto ksi = run("static " + composite + " --units US-ksi");
  EXPECT_EQ(ksi.at("units").at("stress"), "ksi");
  EXPECT_EQ(ksi.at("units").at("display"), "US-ksi");
  const auto& a = us.at("load_cases").at(0);
  const auto& b = ksi.at("load_cases").at(0);
  EXPECT_NEAR(b.at("max_stress").at("value").get<double>(), a.at("max_stress").at("value").get<double>() / 1000.0, 1e-9);
  EXPECT_EQ(b.at("tip").at("deflection"), a.at("tip").at("deflection"));
  EXPECT_EQ(b.at("max_stress").at("margin"), a.at("max_stress").at("margin"));
  // SI-mm: lengths in mm, moments in N*mm, stresses in MPa, q in kPa.
  const auto si = run("static " + composite + " --units SI");
  const auto mm = run("static " + composite + " --units SI-mm");
  const auto& c = si.at("load_cases").at(0);
  const auto& d = mm.at("load_cases").at(0);
  EXPECT_NEAR(d.at("tip").at("deflection").get<double>(), 1000.0 * c.at("tip").at("deflection").get<double>(), 1e-9);
  EXPECT_NEAR(d.at("tip").at("deflection").get<double>(), 25.4 * a.at("tip").at("deflection").get<double>(), 1e-9);
  EXPECT_NEAR(d.at("max_stress").at("value").get<double>(), c.at("max_stress").at("value").get<double>() / 1e6, 1e-9);
  EXPECT_NEAR(d.at("stations").at(1).at("moment").get<double>(), 1000.0 * c.at("stations").at(1).at("moment").get<double>(),
              1e-6);
  const auto trim = run("trim " + composite + " --units SI-mm");
  EXPECT_EQ(trim.at("units").at("dynamic_pressure"), "kPa");
  EXPECT_NEAR(trim.at("trim").at("q").get<double>(), 20.0 * 6.894757293168361, 1e-9);
  EXPECT_EQ(run("trim " + composite + " --units US-ksi").at("trim").at("q"), 20.0);  // psi, not ksi
  // The CSV header carries the display unit; output_units in the file does
  // what --units does, and --units replaces it.
  ASSERT_EQ(RunSting("static " + composite + " --units US-ksi --csv out.csv", dir.path()).exit_code, 0);
  EXPECT_NE(ReadText(dir.path() / "out.csv").find(",stress_ksi,"), std::string::npos);
  auto problem = nlohmann::json::parse(ReadText(SourcePath("problems/hirt_composite.json")));
  problem["output_units"] = {{"stress", "ksi"}};
  WriteText(dir.path() / "p.json", problem.dump());
  const auto file = run("static p.json");
  EXPECT_EQ(file.at("units").at("stress"), "ksi");
  EXPECT_EQ(file.at("load_cases"), ksi.at("load_cases"));
  EXPECT_EQ(run("static p.json --units US").at("units").at("stress"), "psi");
  // A written design stays in the file's units.
  const std::string sizing = "'" + SourcePath("problems/hirt_sizing.json") + "'";
  ASSERT_EQ(RunSting("optimize " + sizing + " --out-problem a.json --json -", dir.path()).exit_code, 0);
  ASSERT_EQ(RunSting("optimize " + sizing + " --units SI-mm --out-problem b.json --json -", dir.path()).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(ReadText(dir.path() / "a.json")), nlohmann::json::parse(ReadText(dir.path() / "b.json")));
  // The influence matrices with a chosen length: the moment follows force x
  // length, so K stays symmetric and each block scales by its unit.
  const std::string si_file = "'" + SourcePath("problems/tutorial_si.json") + "'";
  const auto k_si = run("influence " + si_file);
  const auto k_mm = run("influence " + si_file + " --units length=mm");
  EXPECT_EQ(k_mm.at("units").at("CTM"), "1/N");
  EXPECT_EQ(k_mm.at("units").at("K_zz"), "N/mm");
  const std::size_t n = k_si.at("stations").size();
  const auto& K0 = k_si.at("K");
  const auto& K1 = k_mm.at("K");
  EXPECT_NEAR(K1[0][0].get<double>(), 1e-3 * K0[0][0].get<double>(), 1e-9 * std::fabs(K0[0][0].get<double>()));
  EXPECT_NEAR(K1[0][n].get<double>(), K0[0][n].get<double>(), 1e-9 * std::fabs(K0[0][n].get<double>()));
  EXPECT_EQ(K1[0][n], K1[n][0]);
  EXPECT_NEAR(K1[n][n].get<double>(), 1e3 * K0[n][n].get<double>(), 1e-9 * std::fabs(K0[n][n].get<double>()));
  // A failure's message gives q in the units of the results, with its unit.
  const CliResult diverges = RunSting("divergence '" + SourcePath("problems/tutorial_us.json") + "' --q-max 300 --units SI-mm", dir.path());
  EXPECT_EQ(diverges.exit_code, 1);
  EXPECT_NE(diverges.err.find(" kPa, below q_max"), std::string::npos) << diverges.err;
  // Bad units are bad input naming the option or the JSON pointer.
  const CliResult bad = RunSting("static " + composite + " --units stress=mm", dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--units"), std::string::npos) << bad.err;
  problem["output_units"] = {{"stress", "in"}};
  WriteText(dir.path() / "q.json", problem.dump());
  const CliResult bad_file = RunSting("static q.json", dir.path());
  EXPECT_EQ(bad_file.exit_code, 2);
  EXPECT_NE(bad_file.err.find("/output_units/stress"), std::string::npos) << bad_file.err;
}

}  // namespace
}  // namespace sting::test
