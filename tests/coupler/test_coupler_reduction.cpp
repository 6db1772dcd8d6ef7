// Coupler with its particles divided among processes (set_reduction, particle_history): P
// "processes" as threads of this test, each with its own Coupler and a share of the particles
// that changes at every step (particles change process and order, as in a parallel DEM code),
// their history carried with the particles. The fields and every particle's force must equal
// those of one Coupler holding all particles, to round-off of the sums' order.
#include "cfddem/coupler.h"

#include "flow_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

using namespace cfddem;

namespace {

// Sums over P threads in a fixed order (process 0 first), so every thread gets the same bits.
class ThreadSum {
 public:
  explicit ThreadSum(int p) : parts_(p) {}
  // A handle that knows its process index.
  class Member : public Reduction {
   public:
    Member(ThreadSum &all, int rank) : all_(all), rank_(rank) {}
    void sum(double *values, std::size_t n) override { all_.sum_of(rank_, values, n); }

   private:
    ThreadSum &all_;
    int rank_;
  };
  long calls = 0;    // reductions made (counted once per call of all processes)
  void barrier()
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const long generation = generation_;
    if (++waiting_ == static_cast<int>(parts_.size())) {
      waiting_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != generation; });
    }
  }

 private:
  friend class Member;
  void sum_of(int rank, double *values, std::size_t n)
  {
    parts_[rank].assign(values, values + n);
    barrier();
    for (std::size_t k = 0; k < n; ++k) {
      double s = 0;
      for (const auto &part : parts_) s += part.size() == n ? part[k] : NAN;
      values[k] = s;
    }
    if (rank == 0) ++calls;
    barrier();
  }
  std::vector<std::vector<double>> parts_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int waiting_ = 0;
  long generation_ = 0;
};

CouplerConfig scene()
{
  const Grid g({6, 4, 1}, {0, 0, 0}, {0.03, 0.02, 0.002});
  CouplerConfig cfg = flowtest::channel(g, 2e-3);
  cfg.rheology = RheologyParams{"powerlaw", 0, 0.05, 0.7};    // nonlinear: Picard passes
  cfg.force_gradp = cfg.force_buoyancy = true;
  cfg.gravity = {0, -9.81, 0};
  cfg.void_fraction = "divided";    // a particle over several cells
  cfg.smooth_length = 0.004;
  return cfg;
}

struct Particles {
  std::vector<double> x, v, r, m, other;
};

// 2 per axis in each cell, moved off the lattice, with velocities and non-fluid forces that
// change from step to step.
Particles particles(const Grid &g, int step)
{
  const flowtest::Lattice L = flowtest::lattice(g, 2, 0.0015);
  Particles p{L.x, L.v, L.r, L.mass, std::vector<double>(L.x.size(), 0.0)};
  for (int i = 0; i < L.n(); ++i) {
    p.x[3 * i] += 3e-4 * std::sin(1.3 * i + 0.4 * step);
    p.x[3 * i + 1] += 3e-4 * std::cos(0.7 * i + 0.3 * step);
    p.v[3 * i] = 2e-3 * std::sin(2.1 * i + step);
    p.v[3 * i + 1] = 2e-3 * std::cos(1.7 * i - step);
    p.other[3 * i + 1] = -p.m[i] * 9.81;
  }
  return p;
}

struct Result {
  std::vector<std::vector<double>> pressure, alpha, u;    // per step
  std::vector<std::vector<double>> forces;                // per step, 3 per particle (global order)
};

Result serial(int steps)
{
  Coupler c(scene());
  Result r;
  for (int s = 0; s < steps; ++s) {
    const Particles p = particles(c.grid(), s);
    const int n = static_cast<int>(p.r.size());
    c.set_particles(n, p.x.data(), p.v.data(), p.r.data(), p.m.data(), true, p.other.data());
    c.advance(1e-4);
    std::vector<double> f(3 * n);
    c.particle_forces(f.data());
    r.pressure.push_back(c.pressure());
    r.alpha.push_back(c.void_fraction());
    r.u.push_back(c.face_velocity(0));
    r.forces.push_back(f);
  }
  return r;
}

// P processes; at step s particle i belongs to process (i + s) % P and the processes take
// their particles in reverse order every other step. The history rows travel with the particles
// (kept here by global index, as a DEM code keeps them per atom).
Result divided(int nproc, int steps, ThreadSum &sum)
{
  const Grid g = scene().grid;
  const int n = static_cast<int>(particles(g, 0).r.size());
  constexpr int kRow = Coupler::kParticleHistoryValues;
  std::vector<double> history(kRow * static_cast<std::size_t>(n), 0.0);
  Result r;
  r.forces.assign(steps, std::vector<double>(3 * n, 0.0));
  r.pressure.resize(steps);
  r.alpha.resize(steps);
  r.u.resize(steps);
  std::vector<std::thread> threads;
  std::mutex write;
  for (int rank = 0; rank < nproc; ++rank)
    threads.emplace_back([&, rank] {
      ThreadSum::Member member(sum, rank);
      Coupler c(scene());
      c.set_reduction(&member);
      for (int s = 0; s < steps; ++s) {
        const Particles all = particles(g, s);
        std::vector<int> mine;
        for (int i = 0; i < n; ++i)
          if ((i + s) % nproc == rank) mine.push_back(i);
        if (s % 2) std::reverse(mine.begin(), mine.end());
        Particles p;
        std::vector<double> h;
        for (int i : mine) {
          for (int a = 0; a < 3; ++a) {
            p.x.push_back(all.x[3 * i + a]);
            p.v.push_back(all.v[3 * i + a]);
            p.other.push_back(all.other[3 * i + a]);
          }
          p.r.push_back(all.r[i]);
          p.m.push_back(all.m[i]);
          for (int k = 0; k < kRow; ++k) h.push_back(history[kRow * i + k]);
        }
        const int own = static_cast<int>(mine.size());
        double dummy = 0;
        c.set_particles(own, own ? p.x.data() : &dummy, own ? p.v.data() : &dummy, own ? p.r.data() : &dummy,
                        own ? p.m.data() : &dummy, true, own ? p.other.data() : &dummy);
        // Every particle has the history of the last step after the first.
        c.set_particle_history(s > 0 ? (own ? h.data() : &dummy) : nullptr);
        c.advance(1e-4);
        std::vector<double> f(3 * static_cast<std::size_t>(own) + 1);
        c.particle_forces(f.data());
        h.assign(kRow * static_cast<std::size_t>(own) + 1, 0.0);
        c.particle_history(h.data());
        {
          std::lock_guard<std::mutex> lock(write);
          for (int j = 0; j < own; ++j) {
            for (int a = 0; a < 3; ++a) r.forces[s][3 * mine[j] + a] = f[3 * j + a];
            for (int k = 0; k < kRow; ++k) history[kRow * mine[j] + k] = h[kRow * j + k];
          }
          if (rank == nproc - 1) {
            r.pressure[s] = c.pressure();
            r.alpha[s] = c.void_fraction();
            r.u[s] = c.face_velocity(0);
          }
        }
        sum.barrier();    // every history row written before any process reads the next step's
      }
    });
  for (auto &t : threads) t.join();
  return r;
}

double relative(const std::vector<double> &a, const std::vector<double> &b)
{
  double scale = 0, diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    scale = std::max(scale, std::abs(a[k]));
    diff = std::max(diff, std::abs(a[k] - b[k]));
  }
  return a.size() == b.size() && scale > 0 ? diff / scale : HUGE_VAL;
}

}    // namespace

TEST(CouplerReduction, ParticlesDividedAmongProcessesGiveTheFluidOfOne)
{
  const int steps = 6;
  const Result one = serial(steps);
  for (int nproc : {2, 3}) {
    ThreadSum sum(nproc);
    const Result many = divided(nproc, steps, sum);
    double dp = 0, da = 0, du = 0, df = 0;
    for (int s = 0; s < steps; ++s) {
      dp = std::max(dp, relative(one.pressure[s], many.pressure[s]));
      da = std::max(da, relative(one.alpha[s], many.alpha[s]));
      du = std::max(du, relative(one.u[s], many.u[s]));
      df = std::max(df, relative(one.forces[s], many.forces[s]));
    }
    std::printf("%d processes: max relative difference p %.3e, alpha %.3e, u %.3e, forces %.3e; %ld reductions\n",
                nproc, dp, da, du, df, sum.calls);
    EXPECT_LT(dp, 1e-10) << nproc;
    EXPECT_LT(da, 1e-10) << nproc;
    EXPECT_LT(du, 1e-10) << nproc;
    EXPECT_LT(df, 1e-10) << nproc;
    EXPECT_GT(sum.calls, 3 * steps);    // at least the step's counts, the mapping and one drag pass
  }
}

TEST(CouplerReduction, WithoutAReductionNothingIsSummed)
{
  // One process: set_particle_history with the rows the coupler handed out continues exactly
  // as the coupler keeping them itself (bit for bit: the same operations).
  Coupler kept(scene()), carried(scene());
  constexpr int kRow = Coupler::kParticleHistoryValues;
  std::vector<double> h;
  for (int s = 0; s < 4; ++s) {
    const Particles p = particles(kept.grid(), s);
    const int n = static_cast<int>(p.r.size());
    kept.set_particles(n, p.x.data(), p.v.data(), p.r.data(), p.m.data(), true, p.other.data());
    carried.set_particles(n, p.x.data(), p.v.data(), p.r.data(), p.m.data(), true, p.other.data());
    carried.set_particle_history(s > 0 ? h.data() : nullptr);
    kept.advance(1e-4);
    carried.advance(1e-4);
    std::vector<double> fk(3 * n), fc(3 * n);
    kept.particle_forces(fk.data());
    carried.particle_forces(fc.data());
    h.assign(kRow * static_cast<std::size_t>(n), 0.0);
    carried.particle_history(h.data());
    EXPECT_EQ(fk, fc) << "step " << s;
    EXPECT_EQ(kept.pressure(), carried.pressure()) << "step " << s;
  }
  // The carried coupler's restart state holds no per-particle values; the kept one's does.
  std::vector<double> a, b;
  kept.save_state(a);
  carried.save_state(b);
  EXPECT_GT(a.size(), b.size());
}
