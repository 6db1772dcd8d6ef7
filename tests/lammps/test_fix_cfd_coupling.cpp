// fix cfd/coupling in a LAMMPS instance: Newton's third law of the exchange, rest stays rest,
// terminal settling velocity, Darcy permeability of a frozen bed, work done per effect, restart
// continuity. Reduced sizes; every expected value is a closed form or a conservation law.
#include "fix_cfd_coupling.h"
#include "helpers/lammps_runner.h"

#include "cfddem/coupler.h"
#include "cfddem/drag.h"
#include "cfddem/particle_forces.h"
#include "cfddem/rheology.h"

#include "atom.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using cfddem_test::LammpsInstance;
using LAMMPS_NS::FixCfdCoupling;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A box of spheres (d = 2 mm, 2650 kg/m^3) with no contact model: only the fluid acts.
std::string box_script(double lx, double ly, double lz)
{
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "units si\n"
                "atom_style sphere\n"
                "atom_modify map array\n"
                "boundary f f f\n"
                "region box block 0 %.17g 0 %.17g 0 %.17g units box\n"
                "create_box 1 box\n",
                lx, ly, lz);
  return buf;
}

const char *kParticleSetup = "set type 1 diameter 0.002 density 2650\n"
                             "timestep 1e-5\n";

FixCfdCoupling *coupling_fix(LammpsInstance &lmp, const char *id)
{
  const int ifix = lmp.lmp()->modify->find_fix(id);
  if (ifix < 0) return nullptr;
  return dynamic_cast<FixCfdCoupling *>(lmp.lmp()->modify->fix[ifix]);
}

// Sum over the local atoms of the per-atom fluid force (one rank in these tests).
std::array<double, 3> applied_force(LammpsInstance &lmp, FixCfdCoupling *fix)
{
  std::array<double, 3> sum{0, 0, 0};
  for (int i = 0; i < lmp.lmp()->atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) sum[a] += fix->array_atom[i][a];
  return sum;
}

double total_momentum(LammpsInstance &lmp, int axis)
{
  const char *names[] = {"x", "y", "z"};
  return lmp.equal(std::string("vcm(all,") + names[axis] + ")*mass(all)");
}

}    // namespace

// Over every coupling interval the drag impulse the coupler gives the particles equals the
// impulse it takes from the fluid, and (no contacts: the non-fluid force stays zero) the
// impulse the fix applies over the interval's DEM steps, drag taken exactly step by step, is
// that same impulse plus the closed-form buoyancy -rho_f V_p g N dt, to round-off. The first
// interval starts at setup and gets half a step less: it is only checked for the first two
// properties. Each DEM step changes the particles' momentum by the velocity-Verlet mean of the
// forces the fix applied at its two ends.
TEST(FixCfdCoupling, ThirdLawEveryInterval)
{
  LammpsInstance lmp;
  lmp.commands(box_script(0.03, 0.02, 0.02));
  lmp.commands("lattice sc 0.004 origin 0.4 0.3 0.45\n"
               "create_atoms 1 region box\n");
  lmp.commands(kParticleSetup);
  lmp.commands("velocity all set 1e-3 -2e-3 5e-4\n"
               "fix move all nve\n"
               "fix cfd all cfd/coupling every 10 grid 6 4 4 density 1000 "
               "rheology powerlaw 11 0.41 drag powerlaw forces drag buoyancy gravity 0 0 -9.81 "
               "inlet xhi velocity 1e-3 outlet xlo wall ylo noslip\n"
               "run 0 post no\n");
  FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
  ASSERT_NE(fix, nullptr);
  const int N = fix->coupling_interval();
  const double dt = lmp.lmp()->update->dt;

  const double volume = kPi * 0.002 * 0.002 * 0.002 / 6;
  const std::array<double, 3> buoyancy{0, 0, 1000 * 9.81 * volume * lmp.lmp()->atom->natoms};
  std::array<double, 3> force_before = applied_force(lmp, fix), impulse{0, 0, 0}, exchanged{0, 0, 0};
  bool varied = false;
  for (int step = 1; step <= 6 * N; ++step) {
    std::array<double, 3> p0{};
    for (int a = 0; a < 3; ++a) p0[a] = total_momentum(lmp, a);
    lmp.command("run 1 pre no post no");
    const std::array<double, 3> force_after = applied_force(lmp, fix);
    for (int a = 0; a < 3; ++a) {
      const double change = total_momentum(lmp, a) - p0[a];
      const double expected = 0.5 * dt * (force_before[a] + force_after[a]);
      EXPECT_NEAR(change, expected, 1e-9 * dt * (std::abs(force_before[a]) + std::abs(force_after[a])))
          << "axis " << a << " step " << step;
      if (std::abs(force_after[a] - force_before[a]) > 1e-6 * std::abs(force_after[a])) varied = true;
    }
    if (step % N == 0) {    // a fluid step: the interval before it is complete
      const cfddem::MomentumExchange &ex = fix->coupler().momentum_exchange();
      const double scale = std::abs(ex.to_particles[0]) + std::abs(ex.to_particles[1]) +
          std::abs(ex.to_particles[2]);
      ASSERT_GT(scale, 0) << "no momentum exchanged";
      for (int a = 0; a < 3; ++a) {
        if (step > N)
          EXPECT_NEAR(impulse[a], exchanged[a] + N * dt * buoyancy[a], 1e-9 * scale)
              << "axis " << a << " interval ending at step " << step;
        EXPECT_NEAR(ex.to_particles[a], ex.from_fluid[a], 1e-12 * scale) << "axis " << a;
        EXPECT_DOUBLE_EQ(fix->compute_vector(FixCfdCoupling::ImpulseToParticlesX + a),
                         ex.to_particles[a]);
        EXPECT_DOUBLE_EQ(fix->compute_vector(FixCfdCoupling::ImpulseFromFluidX + a), ex.from_fluid[a]);
        exchanged[a] = ex.to_particles[a];
        impulse[a] = 0;
      }
    }
    for (int a = 0; a < 3; ++a) impulse[a] += dt * force_after[a];
    force_before = force_after;
  }
  EXPECT_TRUE(varied) << "the drag should follow each particle's velocity within the interval";
}

// Particles at rest in fluid at rest with every force switched on but no gravity and no
// inflow: no force, no motion, no pressure.
TEST(FixCfdCoupling, RestStaysAtRest)
{
  LammpsInstance lmp;
  lmp.commands(box_script(0.03, 0.02, 0.02));
  lmp.commands("lattice sc 0.004 origin 0.4 0.3 0.45\n"
               "create_atoms 1 region box\n");
  lmp.commands(kParticleSetup);
  lmp.commands("fix move all nve\n"
               "fix cfd all cfd/coupling every 10 grid 6 4 4 rheology powerlaw 11 0.41 "
               "drag powerlaw forces drag gradp viscous outlet xlo wall ylo noslip\n");
  const double x1 = lmp.equal("x[1]"), x7 = lmp.equal("x[7]");
  lmp.command("run 200 post no");
  FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
  ASSERT_NE(fix, nullptr);
  EXPECT_EQ(fix->fluid_steps(), 21);
  for (int i = 0; i < lmp.lmp()->atom->nlocal; ++i)
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(fix->array_atom[i][a], 0.0);
      EXPECT_EQ(lmp.lmp()->atom->v[i][a], 0.0);
    }
  EXPECT_EQ(lmp.equal("x[1]"), x1);
  EXPECT_EQ(lmp.equal("x[7]"), x7);
  EXPECT_EQ(fix->compute_vector(FixCfdCoupling::InletPressure), 0.0);
  for (double p : fix->coupler().pressure()) EXPECT_EQ(p, 0.0);
}

// One sphere settling under gravity and buoyancy in a viscous Newtonian fluid reaches the
// slip w of beta_eff(w) w = (m - rho V) g, with beta from the Di Felice law at its cell's
// void fraction and beta_eff the exact-exponential coefficient of one interval.
TEST(FixCfdCoupling, TerminalVelocityOfTheDragLaw)
{
  const double d = 0.002, rho_p = 2650, rho_f = 1000, mu = 1.0, g = 9.81;
  LammpsInstance lmp;
  lmp.commands(box_script(0.06, 0.06, 0.18));
  lmp.commands("create_atoms 1 single 0.031 0.029 0.151\n");
  lmp.commands(kParticleSetup);
  lmp.commands("fix move all nve\n"
               "fix grav all gravity 9.81 vector 0 0 -1\n"
               "fix cfd all cfd/coupling every 10 grid 3 3 9 density 1000 rheology newtonian 1.0 "
               "drag difelice forces drag buoyancy outlet zhi\n"
               "run 1500 post no\n");
  FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
  ASSERT_NE(fix, nullptr);
  const cfddem::Coupler &c = fix->coupler();
  const double vz = lmp.lmp()->atom->v[0][2];
  const double z = lmp.lmp()->atom->x[0][2];

  // Fluid velocity in the particle's cell ("centre" mapping: the particle's weight is there).
  const cfddem::Grid &grid = c.grid();
  const size_t cell = grid.index(grid.cell_of(0, 0.031), grid.cell_of(1, 0.029), grid.cell_of(2, z));
  const double uz = c.cell_velocity()[3 * cell + 2];
  const double alpha = c.void_fraction()[cell];
  const double volume = kPi * d * d * d / 6, mass = rho_p * volume;
  EXPECT_NEAR(alpha, 1 - volume / grid.cell_volume(), 1e-12);

  cfddem::RheologyParams params;
  params.name = "newtonian";
  params.mu = mu;
  const auto rheology = cfddem::make_rheology(params);
  const auto drag = cfddem::make_drag("difelice");
  const double dt_c = fix->coupling_interval() * lmp.lmp()->update->dt;
  const double weight = (mass - rho_f * volume) * g;
  // The held drag is the interval mean under the other force (gravity, passed by the fix):
  // at terminal velocity D = beta_eff w + (1 - beta_eff/beta) weight = weight, i.e. the drag
  // law's own beta(w) w = weight (beta_eff alone settled at beta_eff(w) w = weight, too fast).
  auto excess = [&](double w) {
    const double beta = drag->beta({w, alpha, d, rho_f}, *rheology);
    return beta * w - weight;
  };
  const double beta_dt_m = drag->beta({3.6e-3, alpha, d, rho_f}, *rheology) * dt_c / mass;
  std::printf("beta dt_CFD/m = %.4f at the settling slip\n", beta_dt_m);
  double lo = 0, hi = 1;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? hi : lo) = mid;
  }
  const double slip = 0.5 * (lo + hi);
  std::printf("settling: v_z %.6e m/s, fluid u_z %.3e m/s, drag-law slip %.6e m/s, alpha %.6f\n",
              vz, uz, slip, alpha);
  EXPECT_GT(slip, 1e-3);    // a real settling speed (Stokes estimate 3.6 mm/s)
  EXPECT_LT(std::abs(uz), 0.1 * slip) << "the fluid should stay nearly quiescent";
  EXPECT_NEAR(vz, uz - slip, 2e-3 * slip) << "slip " << slip << " fluid " << uz;
}

// A grain on a spring (fix spring/self, k) in a viscous fluid at rest oscillates as the damped
// oscillator m x'' = -k x - beta x': its amplitude decays as exp(-beta t/(2m)) whatever the
// coupling interval, with beta the drag law's coefficient. The spring's period is about 3
// coupling intervals at every 10, the band where a drag that answers the spring force one
// interval late pumps the oscillation instead of damping it.
TEST(FixCfdCoupling, GrainOnASpringDecaysAtTheDragRateWhateverTheInterval)
{
  const double d = 0.002, rho_f = 1000, mu = 1.0, k = 5000.0, v0 = 1e-3, dt = 1e-5;
  const double volume = kPi * d * d * d / 6, mass = 2650 * volume;
  auto decay_rate = [&](int every, double *beta_used) {
    LammpsInstance lmp;
    lmp.commands(box_script(0.06, 0.06, 0.18));
    lmp.commands("create_atoms 1 single 0.031 0.029 0.091\n");
    lmp.commands(kParticleSetup);
    lmp.commands("fix move all nve\nfix spring all spring/self " + std::to_string(k) + " x\n"
                 "velocity all set " + std::to_string(v0) + " 0 0\n"
                 "fix cfd all cfd/coupling every " + std::to_string(every) +
                 " grid 3 3 9 density 1000 rheology newtonian 1.0 drag difelice forces drag "
                 "outlet zhi\n");
    const double x0 = 0.031;
    std::vector<double> t, a;    // times and sizes of the displacement's extrema
    double prev2 = 0, prev1 = 0;
    for (int step = 1; step <= 800; ++step) {
      lmp.command("run 1 pre no post no");
      const double u = lmp.lmp()->atom->x[0][0] - x0;
      if (step >= 3 && std::fabs(prev1) > std::fabs(prev2) && std::fabs(prev1) >= std::fabs(u)) {
        // parabola through the three samples: the extremum's time and size
        const double den = prev2 - 2 * prev1 + u;
        const double shift = den != 0 ? 0.5 * (prev2 - u) / den : 0.0;
        t.push_back((step - 1 + shift) * dt);
        a.push_back(std::fabs(prev1 - 0.25 * (prev2 - u) * shift));
      }
      prev2 = prev1;
      prev1 = u;
    }
    const cfddem::Coupler &c = coupling_fix(lmp, "cfd")->coupler();
    const cfddem::Grid &grid = c.grid();
    const double alpha = c.void_fraction()[grid.index(grid.cell_of(0, 0.031), grid.cell_of(1, 0.029),
                                                      grid.cell_of(2, 0.091))];
    cfddem::RheologyParams params;
    params.name = "newtonian";
    params.mu = mu;
    const auto rheology = cfddem::make_rheology(params);
    // beta at half the first velocity amplitude (Re < 1e-3: beta is nearly the Stokes value)
    *beta_used = cfddem::make_drag("difelice")->beta({0.5 * v0, alpha, d, rho_f}, *rheology);
    EXPECT_GE(a.size(), 10u) << "every " << every << ": too few extrema";
    if (a.size() < 10) return 0.0;
    // least-squares slope of ln a against t over the extrema
    double st = 0, sa = 0, stt = 0, sta = 0;
    const int n = static_cast<int>(a.size());
    for (int j = 0; j < n; ++j) {
      const double la = std::log(a[j]);
      st += t[j];
      sa += la;
      stt += t[j] * t[j];
      sta += t[j] * la;
    }
    return -(n * sta - st * sa) / (n * stt - st * st);
  };
  double beta = 0;
  const double gamma1 = decay_rate(1, &beta);
  const double expected = beta / (2 * mass);
  const double period = 2 * kPi / std::sqrt(k / mass - expected * expected);
  for (int every : {1, 10, 25}) {
    const double gamma = every == 1 ? gamma1 : decay_rate(every, &beta);
    std::printf("every %2d: decay rate %.5g 1/s, closed form beta/(2m) = %.5g 1/s (period %.2f "
                "coupling intervals)\n", every, gamma, expected, period / (every * dt));
    EXPECT_NEAR(gamma / expected, 1.0, 0.03) << "every " << every;
    EXPECT_NEAR(gamma / gamma1, 1.0, 0.005) << "every " << every << " against every 1";
  }
}

// Water through a frozen simple-cubic bed with the same void fraction in every cell. Model A
// with Di Felice drag gives alpha dp/dx = (n_c / V_cell) beta U/alpha, hence
//   k = mu V_cell alpha^2 / (n_c beta(U/alpha)),
// and the measured k = Q mu L/(A p_inlet) with L the bed length (the inlet pressure is the mean
// on the inlet face; the outlet holds p = 0 at its face).
TEST(FixCfdCoupling, PermeabilityOfAFrozenBedMatchesTheDragClosedForm)
{
  const double lx = 0.024, ly = 0.012, lz = 0.012, U = 1e-3, mu = 1e-3, rho = 1000, d = 0.002;
  LammpsInstance lmp;
  lmp.commands(box_script(lx, ly, lz));
  lmp.commands("lattice sc 0.003 origin 0.5 0.5 0.5\n"
               "create_atoms 1 region box\n");
  lmp.commands(kParticleSetup);
  // No time integration: the bed is frozen (and says so, for the plain beta).
  lmp.commands("fix cfd all cfd/coupling every 10 grid 4 2 2 density 1000 rheology newtonian 1e-3 "
               "drag difelice forces drag inlet xhi velocity 1e-3 outlet xlo frozen yes\n"
               "run 300 post no\n");
  FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
  ASSERT_NE(fix, nullptr);
  ASSERT_EQ(lmp.lmp()->atom->natoms, 8 * 4 * 4);
  const cfddem::Coupler &c = fix->coupler();
  const double vcell = c.grid().cell_volume();
  const double alpha = 1 - 8 * kPi * d * d * d / 6 / vcell;
  for (double a : c.void_fraction()) EXPECT_NEAR(a, alpha, 1e-12);

  cfddem::RheologyParams params;
  params.name = "newtonian";
  params.mu = mu;
  const auto rheology = cfddem::make_rheology(params);
  const double beta = cfddem::make_drag("difelice")->beta({U / alpha, alpha, d, rho}, *rheology);
  const double k_model = mu * vcell * alpha * alpha / (8 * beta);

  const double area = ly * lz, Q = fix->compute_vector(FixCfdCoupling::InletFlow);
  EXPECT_NEAR(Q, U * area, 1e-9 * U * area);
  EXPECT_NEAR(fix->compute_vector(FixCfdCoupling::OutletFlow), Q, 1e-6 * Q);
  const double p_in = fix->compute_vector(FixCfdCoupling::InletPressure);
  ASSERT_GT(p_in, 0);
  const double k = Q * mu * lx / (area * p_in);
  std::printf("permeability: alpha %.4f  k = %.6e m^2 (model closed form %.6e), dp %.4g Pa\n",
              alpha, k, k_model, p_in);
  EXPECT_NEAR(k / k_model, 1.0, 1e-4);
}

// The same bed driven by a pressure inlet (p = P at the xhi face, p = 0 at xlo): the flow obeys
// Q = k(U) A P/(mu L) with k(U) the closed form at the resulting superficial speed U = Q/A.
TEST(FixCfdCoupling, PressureInletDrivesTheDarcyFlowOfTheClosedForm)
{
  const double lx = 0.024, ly = 0.012, lz = 0.012, P = 0.05, mu = 1e-3, rho = 1000, d = 0.002;
  LammpsInstance lmp;
  lmp.commands(box_script(lx, ly, lz));
  lmp.commands("lattice sc 0.003 origin 0.5 0.5 0.5\n"
               "create_atoms 1 region box\n");
  lmp.commands(kParticleSetup);
  // Pressure-driven flow through the bed accelerates with the time constant rho alpha/K_sl
  // (about 0.8 s here); the frozen bed allows a long step, dt_CFD = 0.01 s, run for 10 s.
  lmp.commands("timestep 1e-3\n"
               "fix cfd all cfd/coupling every 10 grid 4 2 2 density 1000 rheology newtonian 1e-3 "
               "drag difelice forces drag inlet xhi pressure 0.05 outlet xlo frozen yes\n"
               "run 10000 post no\n");
  FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
  ASSERT_NE(fix, nullptr);
  const cfddem::Coupler &c = fix->coupler();
  const double vcell = c.grid().cell_volume();
  const double alpha = 1 - 8 * kPi * d * d * d / 6 / vcell;
  const double area = ly * lz, Q = fix->compute_vector(FixCfdCoupling::InletFlow);
  ASSERT_GT(Q, 0);
  EXPECT_NEAR(fix->compute_vector(FixCfdCoupling::OutletFlow), Q, 1e-6 * Q);
  cfddem::RheologyParams params;
  params.name = "newtonian";
  params.mu = mu;
  const auto rheology = cfddem::make_rheology(params);
  const double U = Q / area;
  const double beta = cfddem::make_drag("difelice")->beta({U / alpha, alpha, d, rho}, *rheology);
  const double k_model = mu * vcell * alpha * alpha / (8 * beta);
  const double k = Q * mu * lx / (area * P);
  std::printf("pressure inlet: U %.6e m/s, k = %.6e m^2 (closed form %.6e)\n", U, k, k_model);
  EXPECT_NEAR(k / k_model, 1.0, 1e-4);
}

// `hele-shaw yes` without `gap` takes the gap b from the box's z extent (doc), here 4 mm, not
// the paper's 2 mm. Uniform inflow U through a slot of length L with slip side walls and no
// particles: the gap friction alone balances the pressure gradient, dp/dx = 12 mu U/b^2
// (plane Poiseuille across the gap), so the inlet pressure (read on the inlet face) is
// 12 mu U L/b^2. An explicit `gap 0.002` gives 4x that.
TEST(FixCfdCoupling, HeleShawDefaultGapIsTheBoxDepth)
{
  const double lx = 0.02, ly = 0.01, lz = 0.004, mu = 1.0, U = 1e-3;
  for (const std::string gap : {"", " gap 0.002"}) {
    LammpsInstance lmp;
    lmp.commands(box_script(lx, ly, lz));
    lmp.commands("timestep 1e-5\n"
                 "fix cfd all cfd/coupling every 10 grid 4 2 1 rheology newtonian 1.0 "
                 "inlet xlo velocity 1e-3 outlet xhi hele-shaw yes" + gap + "\n"
                 "run 100 post no\n");
    const double b = gap.empty() ? lz : 0.002;
    const double expected = 12.0 * mu * U * lx / (b * b);    // the inlet pressure is read on the inlet face
    const double p = lmp.equal("f_cfd[1]");
    std::printf("hele-shaw%s: p_inlet %.10g Pa, 12 mu U L/b^2 = %.10g Pa\n", gap.c_str(), p,
                expected);
    EXPECT_NEAR(p, expected, 1e-6 * expected) << "gap '" << gap << "'";
  }
}

// Work per effect: what is off is not computed, a Newtonian fluid computes no shear rates, a
// frozen bed is mapped once, a one-layer grid carries no third velocity component.
TEST(FixCfdCoupling, WorkPerEffect)
{
  {
    LammpsInstance lmp;
    lmp.commands(box_script(0.024, 0.012, 0.012));
    lmp.commands("lattice sc 0.003 origin 0.5 0.5 0.5\ncreate_atoms 1 region box\n");
    lmp.commands(kParticleSetup);
    lmp.commands("fix cfd all cfd/coupling every 5 grid 4 2 2 rheology newtonian 1e-3 "
                 "drag difelice forces drag inlet xhi velocity 1e-3 outlet xlo frozen yes\n"
                 "run 50 post no\n");
    FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
    ASSERT_NE(fix, nullptr);
    const cfddem::CouplerCounters &n = fix->coupler().counters();
    EXPECT_EQ(n.steps, 11);
    EXPECT_EQ(n.remaps, 1) << "a frozen bed is mapped once";
    EXPECT_EQ(n.remaps_skipped, 10);
    EXPECT_EQ(fix->remaps_requested(), 1);
    EXPECT_GT(n.drag_evaluations, 0);
    EXPECT_EQ(n.shear_rate_evaluations, 0) << "Newtonian: no shear rates";
    EXPECT_EQ(n.gradp_evaluations, 0);
    EXPECT_EQ(n.viscous_evaluations, 0);
    EXPECT_EQ(n.buoyancy_evaluations, 0);
  }
  {
    LammpsInstance lmp;
    lmp.commands(box_script(0.024, 0.012, 0.002));
    lmp.commands("lattice sc 0.003 origin 0.5 0.5 0.5\ncreate_atoms 1 region box\n");
    lmp.commands(kParticleSetup);
    lmp.commands("velocity all set 1e-3 0 0\n"
                 "fix move all nve\n"
                 "fix cfd all cfd/coupling every 5 grid 4 2 1 rheology powerlaw 11 0.41 "
                 "drag powerlaw forces drag gradp viscous buoyancy gravity 0 -9.81 0 "
                 "inlet xhi velocity 1e-3 outlet xlo\n"
                 "run 50 post no\n");
    FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
    ASSERT_NE(fix, nullptr);
    const cfddem::CouplerCounters &n = fix->coupler().counters();
    EXPECT_EQ(n.steps, 11);
    EXPECT_EQ(n.remaps, 11) << "a moving bed is remapped at every fluid step";
    EXPECT_EQ(n.remaps_skipped, 0);
    EXPECT_GT(n.shear_rate_evaluations, 0);
    EXPECT_GT(n.gradp_evaluations, 0);
    EXPECT_GT(n.viscous_evaluations, 0);
    EXPECT_GT(n.buoyancy_evaluations, 0);
    EXPECT_TRUE(fix->coupler().grid().is2d());
    EXPECT_TRUE(fix->coupler().face_velocity(2).empty()) << "nz = 1 pays for no z velocity";
  }
}

// 2N steps in one go versus N steps, write_restart, read_restart in a new instance and N more:
// the inlet pressure at every fluid step and the per-atom forces agree bit for bit.
TEST(FixCfdCoupling, RestartContinuesAsIfNeverStopped)
{
  const std::string dir = cfddem_test::make_temp_dir("cfd_restart_");
  const std::string restart = dir + "/coupling.restart";
  const std::string fix_line =
      "fix cfd all cfd/coupling every 10 grid 6 4 1 density 1000 rheology powerlaw 11 0.41 "
      "drag powerlaw forces drag gradp buoyancy inlet xhi velocity v_U patch y 0.006 0.014 "
      "outlet xlo outlet ylo outlet yhi\n";
  const std::string dynamics = "variable U equal 1e-3*step/100\n"
                               "fix move all nve\n"
                               "fix grav all gravity 9.81 vector 0 -1 0\n";
  auto setup = [&](LammpsInstance &lmp) {
    lmp.commands(box_script(0.03, 0.02, 0.002));
    lmp.commands("lattice sc 0.0035 origin 0.5 0.5 0.5\n"
                 "region fill block 0 0.03 0.003 0.02 0 0.002 units box\n"
                 "create_atoms 1 region fill\n");
    lmp.commands(kParticleSetup);
  };
  auto record = [](LammpsInstance &lmp, int intervals, std::vector<double> &p) {
    for (int k = 0; k < intervals; ++k) {
      lmp.command("run 10 post no");
      p.push_back(lmp.equal("f_cfd[1]"));
    }
  };
  auto forces_by_tag = [](LammpsInstance &lmp) {
    FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
    std::map<int, std::array<double, 6>> out;
    auto *atom = lmp.lmp()->atom;
    for (int i = 0; i < atom->nlocal; ++i)
      out[static_cast<int>(atom->tag[i])] = {fix->array_atom[i][0], fix->array_atom[i][1],
                                             fix->array_atom[i][2], atom->x[i][0], atom->x[i][1],
                                             atom->v[i][1]};
    return out;
  };

  std::vector<double> p_straight, p_restarted;
  std::map<int, std::array<double, 6>> f_straight, f_restarted;
  {
    LammpsInstance lmp;
    setup(lmp);
    lmp.commands(dynamics + fix_line);
    record(lmp, 8, p_straight);
    f_straight = forces_by_tag(lmp);
  }
  {
    LammpsInstance lmp;
    setup(lmp);
    lmp.commands(dynamics + fix_line);
    record(lmp, 4, p_restarted);
    lmp.command("write_restart " + restart);
  }
  {
    LammpsInstance lmp;
    lmp.command("read_restart " + restart);
    lmp.commands(dynamics + fix_line);
    FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
    ASSERT_NE(fix, nullptr);
    EXPECT_EQ(fix->fluid_steps(), 5);    // the setup step at 0 and four intervals
    EXPECT_EQ(lmp.equal("f_cfd[1]"), p_restarted.back()) << "vector restored before the run";
    record(lmp, 4, p_restarted);
    f_restarted = forces_by_tag(lmp);
  }
  ASSERT_EQ(p_straight.size(), p_restarted.size());
  EXPECT_GT(p_straight.back(), 0);
  for (size_t k = 0; k < p_straight.size(); ++k)
    EXPECT_EQ(p_straight[k], p_restarted[k]) << "fluid step " << k + 1;
  ASSERT_EQ(f_straight.size(), f_restarted.size());
  for (const auto &[tag, values] : f_straight)
    for (int c = 0; c < 6; ++c) EXPECT_EQ(values[c], f_restarted[tag][c]) << "atom " << tag;
}

// The per-DEM-step drag of a group "all" runs over blocks of 4 atoms in vector registers
// (where the CPU has AVX2); for any other group it takes the atoms one by one. With the same
// atoms in both (a group holding every atom), the two forms must give the same bits: every
// atom's fluid force, position and velocity after 6 coupling intervals, for atoms of 5
// diameters (5 gains), moving, under gravity and springs (a non-fluid force that changes
// every step), 46 of them (the last two after the blocks of 4).
TEST(FixCfdCoupling, VectorStepDragGivesTheBitsOfTheAtomByAtomForm)
{
  auto run = [](const char *group) {
    LammpsInstance lmp;
    lmp.commands(box_script(0.03, 0.02, 0.002));
    lmp.commands("lattice sc 0.0035 origin 0.5 0.5 0.5\n"
                 "region fill block 0 0.03 0.003 0.02 0 0.002 units box\n"
                 "create_atoms 1 region fill\n"
                 "create_atoms 1 single 0.0281 0.0012 0.001 units box\n");
    lmp.commands(kParticleSetup);
    lmp.commands("variable dia atom 0.0012+0.0002*(id%5)\n"
                 "set group all diameter v_dia\n"
                 "variable vx atom 2e-3*sin(id)\n"
                 "variable vy atom 1e-3*cos(3*id)\n"
                 "set group all vx v_vx vy v_vy\n"
                 "group grains type 1\n"
                 "fix move all nve\n"
                 "fix grav all gravity 9.81 vector 0 -1 0\n"
                 "fix tie all spring/self 2e-2\n");
    lmp.commands(std::string("fix cfd ") + group +
                 " cfd/coupling every 10 grid 6 4 1 density 1000 rheology powerlaw 11 0.41 "
                 "drag powerlaw forces drag gradp buoyancy inlet xhi velocity 1e-3 patch y 0.006 0.014 "
                 "outlet xlo outlet ylo outlet yhi\n"
                 "run 60 post no\n");
    FixCfdCoupling *fix = coupling_fix(lmp, "cfd");
    std::map<int, std::array<double, 9>> out;
    auto *atom = lmp.lmp()->atom;
    for (int i = 0; i < atom->nlocal; ++i) {
      std::array<double, 9> &r = out[static_cast<int>(atom->tag[i])];
      for (int a = 0; a < 3; ++a) {
        r[a] = fix->array_atom[i][a];
        r[3 + a] = atom->x[i][a];
        r[6 + a] = atom->v[i][a];
      }
    }
    return out;
  };
  const auto blocks = run("all"), one_by_one = run("grains");
  ASSERT_EQ(blocks.size(), 46u);
  ASSERT_EQ(one_by_one.size(), 46u);
  double largest = 0;
  for (const auto &[tag, values] : blocks) {
    largest = std::max(largest, std::abs(values[1]));
    for (int c = 0; c < 9; ++c) EXPECT_EQ(values[c], one_by_one.at(tag)[c]) << "atom " << tag << " value " << c;
  }
  EXPECT_GT(largest, 0) << "the fluid force must act";
}
