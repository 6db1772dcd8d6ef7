// Helpers shared by the LAMMPS-side tests: the one subprocess runner and the one in-process
// instance.
//  - run_lmp(): run lmp_cfddem (CFDDEM_LMP) on an input in a fresh temporary folder as a
//    subprocess; for error paths, since the Debian LAMMPS exits the process on error->all(),
//    and for runs on several MPI ranks.
//  - LammpsInstance: an in-process LAMMPS with the cfddem styles registered
//    (-log none -screen none), for tests that read forces and fix/compute values directly.
#ifndef CFDDEM_TESTS_LAMMPS_RUNNER_H
#define CFDDEM_TESTS_LAMMPS_RUNNER_H

#include <array>
#include <map>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace cfddem_test {

using PerAtom = std::map<int, std::array<double, 3>>;    // atom ID -> 3-vector

// What run_lmp does with the folder it ran in: keep it for the caller to read files from (and
// remove), or remove it once the output has been read.
enum class Workdir { keep, remove };

struct RunResult {
  int exit_code = -1;     // process exit status; -1 if it did not exit normally
  std::string stdout_text;
  std::string stderr_text;
  std::string workdir;    // where it ran (Workdir::keep: inputs and outputs stay there)
  std::string output() const { return stdout_text + stderr_text; }
};

// A new empty folder under the system temporary directory.
std::string make_temp_dir(const std::string &prefix);

// Writes input_text to in.test in a new temporary folder and runs
//   [mpirun -np nprocs] CFDDEM_LMP -in in.test -log log.lammps EXTRA_ARGS...
// there, with a time limit of timeout_s seconds (exit code 124 when it was hit).
RunResult run_lmp(const std::string &input_text, const std::vector<std::string> &extra_args = {},
                  int nprocs = 1, int timeout_s = 300, Workdir workdir = Workdir::keep);

// Runs an existing input file (path absolute or relative to the caller's folder) the same way.
RunResult run_lmp_file(const std::string &input_path,
                       const std::vector<std::string> &extra_args = {}, int nprocs = 1,
                       int timeout_s = 300);

// Runs a shell command line in workdir, capturing stdout and stderr.
RunResult run_command(const std::string &command, const std::string &workdir,
                      int timeout_s = 300);

// An in-process LAMMPS instance with cfddem_register() applied. MPI is initialised on first
// use if the test program has not done it.
// The number after the last "TAG " in text (a value a style printed), NaN when absent.
double last_printed(const std::string &text, const std::string &tag);

class LammpsInstance {
 public:
  explicit LammpsInstance(const std::vector<std::string> &extra_args = {});
  ~LammpsInstance();
  LammpsInstance(const LammpsInstance &) = delete;
  LammpsInstance &operator=(const LammpsInstance &) = delete;

  LAMMPS_NS::LAMMPS *lmp() { return lmp_; }
  void command(const std::string &line);
  // Runs each line of a multi-line string.
  void commands(const std::string &text);
  // Value of an equal-style expression, e.g. "f_wall[2]" or "c_ke" (wrapped in v_ style).
  double equal(const std::string &expression);
  // Local index of the atom with this tag (owned or ghost), or -1 when not present here.
  int local_index(int tag);
  // "x", "v", "f", "omega" or "torque" of the owned atoms by atom ID (single-rank runs).
  PerAtom per_atom(const std::string &name);
  // 1-based element n of fix ID's global vector, as f_ID[n] in an input; NaN (and a test
  // failure) when there is no such fix.
  double fix_vector(const std::string &id, int n);

 private:
  LAMMPS_NS::LAMMPS *lmp_ = nullptr;
};

}    // namespace cfddem_test

#endif
