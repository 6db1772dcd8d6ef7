// fix cfd/coupling on 1, 2 and 4 MPI ranks (mpirun subprocesses of lmp_cfddem): the fluid is
// replicated and fed the particles in atom-ID order, so the injection pressure history, the
// total fluid force and the solver iterations agree across rank counts to round-off of the DEM
// (1e-8 relative required before fracture; DESIGN.md section 8).
#include "helpers/lammps_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct History {
  std::vector<long> step;
  std::vector<double> pressure, force_x;
  std::vector<int> iterations;
};

History run_layer(int nprocs)
{
  const std::string input = std::string(CFDDEM_INPUTS_DIR) + "/examples/in.coupling_layer";
  const auto result =
      cfddem_test::run_lmp_file(input, {"-var", "steps", "300", "-var", "out", "layer"}, nprocs, 240);
  EXPECT_EQ(result.exit_code, 0) << result.output();
  EXPECT_NE(result.output().find("fluid replicated on each of " + std::to_string(nprocs) + " rank(s)"),
            std::string::npos)
      << result.output();
  History h;
  std::ifstream in(result.workdir + "/layer.p.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("P ", 0) != 0) continue;
    std::istringstream words(line.substr(2));
    long step;
    double p, fx;
    int it;
    words >> step >> p >> fx >> it;
    h.step.push_back(step);
    h.pressure.push_back(p);
    h.force_x.push_back(fx);
    h.iterations.push_back(it);
  }
  return h;
}

double max_relative_difference(const std::vector<double> &a, const std::vector<double> &b)
{
  double scale = 0, diff = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(a[i]));
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  return scale > 0 ? diff / scale : diff;
}

}    // namespace

TEST(FixCfdCouplingParallel, OneTwoAndFourRanksAgree)
{
  const History serial = run_layer(1);
  ASSERT_EQ(serial.step.size(), 31u);
  EXPECT_GT(serial.pressure.back(), 0);
  for (int nprocs : {2, 4}) {
    const History par = run_layer(nprocs);
    ASSERT_EQ(par.step, serial.step) << nprocs << " ranks";
    const double dp = max_relative_difference(serial.pressure, par.pressure);
    const double df = max_relative_difference(serial.force_x, par.force_x);
    std::printf("%d ranks: max relative difference of inlet pressure %.3e, of fluid force %.3e\n",
                nprocs, dp, df);
    EXPECT_LT(dp, 1e-8) << nprocs << " ranks";
    EXPECT_LT(df, 1e-8) << nprocs << " ranks";
    EXPECT_EQ(par.iterations, serial.iterations) << nprocs << " ranks";
  }
}
