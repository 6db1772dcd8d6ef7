#include "lammps_runner.h"

#include "cfddem_lammps.h"

#include "atom.h"
#include "fix.h"
#include "modify.h"
#include "input.h"
#include "lammps.h"
#include "variable.h"

#include <mpi.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cfddem_test {

namespace {

std::string read_text(const fs::path &path)
{
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string shell_quote(const std::string &word)
{
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string lmp_command(const std::string &input, const std::vector<std::string> &extra_args,
                        int nprocs)
{
  std::string cmd;
  // Tests may run as root (containers, CI); Open MPI refuses that unless told.
  if (nprocs > 1)
    cmd = "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np " +
          std::to_string(nprocs) + " ";
  cmd += shell_quote(CFDDEM_LMP) + " -in " + shell_quote(input) + " -log log.lammps";
  for (const auto &arg : extra_args) cmd += " " + shell_quote(arg);
  return cmd;
}

// Makes sure MPI is up for in-process instances and shut down at program exit.
struct MpiSession {
  MpiSession()
  {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      MPI_Init(nullptr, nullptr);
      owner = true;
    }
  }
  ~MpiSession()
  {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owner && !finalized) MPI_Finalize();
  }
  bool owner = false;
};

void ensure_mpi()
{
  static MpiSession session;
}

}    // namespace

std::string make_temp_dir(const std::string &prefix)
{
  std::string pattern = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!mkdtemp(buffer.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  return buffer.data();
}

RunResult run_command(const std::string &command, const std::string &workdir, int timeout_s)
{
  RunResult result;
  result.workdir = workdir;
  // A test program that has initialised MPI in-process carries the singleton's OMPI_/PMIX_
  // variables; a child mpirun would take them as its own and fail, so drop them.
  const std::string clean_env =
      "unset $(env | sed -n 's/^\\(OMPI_[A-Za-z0-9_]*\\|PMIX_[A-Za-z0-9_]*\\|OPAL_[A-Za-z0-9_]*\\)=.*/\\1/p'); ";
  const std::string line = clean_env + "cd " + shell_quote(workdir) + " && timeout " +
                           std::to_string(timeout_s) + " " + command +
                           " > run.stdout 2> run.stderr < /dev/null";
  const int status = std::system(line.c_str());
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  result.stdout_text = read_text(fs::path(workdir) / "run.stdout");
  result.stderr_text = read_text(fs::path(workdir) / "run.stderr");
  return result;
}

RunResult run_lmp(const std::string &input_text, const std::vector<std::string> &extra_args,
                  int nprocs, int timeout_s, Workdir workdir)
{
  const std::string dir = make_temp_dir("cfddem_lmp_");
  std::ofstream(fs::path(dir) / "in.test") << input_text;
  RunResult result = run_command(lmp_command("in.test", extra_args, nprocs), dir, timeout_s);
  if (workdir == Workdir::remove) {
    fs::remove_all(dir);
    result.workdir.clear();
  }
  return result;
}

RunResult run_lmp_file(const std::string &input_path, const std::vector<std::string> &extra_args,
                       int nprocs, int timeout_s)
{
  const std::string dir = make_temp_dir("cfddem_lmp_");
  return run_command(lmp_command(fs::absolute(input_path).string(), extra_args, nprocs), dir,
                     timeout_s);
}

LammpsInstance::LammpsInstance(const std::vector<std::string> &extra_args)
{
  ensure_mpi();
  // CFDDEM_TEST_SCREEN=1 shows the LAMMPS output (error messages) when debugging a test.
  std::vector<std::string> words = {"cfddem_test", "-log", "none", "-nocite"};
  if (!std::getenv("CFDDEM_TEST_SCREEN")) words.insert(words.end(), {"-screen", "none"});
  words.insert(words.end(), extra_args.begin(), extra_args.end());
  std::vector<char *> argv;
  for (auto &w : words) argv.push_back(w.data());
  lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
  if (cfddem_register(lmp_) <= 0) throw std::runtime_error("cfddem_register registered nothing");
}

LammpsInstance::~LammpsInstance()
{
  delete lmp_;
}

void LammpsInstance::command(const std::string &line)
{
  lmp_->input->one(line);
}

void LammpsInstance::commands(const std::string &text)
{
  std::istringstream in(text);
  std::string line, pending;
  while (std::getline(in, line)) {
    // Honour LAMMPS's '&' continuation so multi-line commands can be pasted as they are.
    const auto last = line.find_last_not_of(" \t");
    if (last != std::string::npos && line[last] == '&') {
      pending += line.substr(0, last) + " ";
      continue;
    }
    pending += line;
    command(pending);
    pending.clear();
  }
  if (!pending.empty()) command(pending);
}

double LammpsInstance::equal(const std::string &expression)
{
  return lmp_->input->variable->compute_equal(expression);
}

PerAtom LammpsInstance::per_atom(const std::string &name)
{
  LAMMPS_NS::Atom *atom = lmp_->atom;
  double **data = name == "x" ? atom->x
      : name == "v"           ? atom->v
      : name == "f"           ? atom->f
      : name == "omega"       ? atom->omega
      : name == "torque"      ? atom->torque
                              : nullptr;
  if (!data) throw std::runtime_error("unknown per-atom field " + name);
  PerAtom out;
  for (int i = 0; i < atom->nlocal; i++) out[atom->tag[i]] = {data[i][0], data[i][1], data[i][2]};
  return out;
}

int LammpsInstance::local_index(int tag)
{
  return lmp_->atom->map(tag);
}

double last_printed(const std::string &text, const std::string &tag)
{
  const std::regex pattern(tag + " ([-+0-9.eE]+)");
  double value = std::nan("");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator(); ++it)
    value = std::stod((*it)[1]);
  return value;
}

double LammpsInstance::fix_vector(const std::string &id, int n)
{
  auto *modify = lmp_->modify;
  const int ifix = modify->find_fix(id);
  if (ifix < 0) ADD_FAILURE() << "no fix " << id;
  return ifix < 0 ? std::nan("") : modify->fix[ifix]->compute_vector(n - 1);
}

}    // namespace cfddem_test
