// The divided void-fraction model against the closed form of a sphere cut by a plane: a
// sphere of radius r whose centre lies at distance s from a cell face puts the volume of the
// spherical segment beyond the face into the next cell,
//   F(s) = (r - s)^2 (2 r + s) / (4 r^3)   for 0 <= s <= r (and 1 - F(-s) for s < 0).
// Swept across the face, the share the mapping puts beyond it is a step function (28 pieces of
// 1/28) that must follow F; and its moments are the sphere's: the integral over s of the share
// is r (the sphere is symmetric about its centre), and the integral of 2 s times the share is
// <x^2> - r^2, with <x^2> the mean of x^2 over the sphere's volume, r^2/5. That second moment is what the
// radii at which the pieces are sampled set (an outer shell sampled too far out spreads the
// particle's volume too wide), whatever the directions.
#include "cfddem/grid.h"
#include "cfddem/void_fraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace cfddem;

namespace {

// 5 mm cells, a 1.5 mm sphere: crossing one face only along the swept axis.
const Grid kGrid({6, 6, 6}, {0, 0, 0}, {0.03, 0.03, 0.03});

// Share of the sphere's volume beyond a plane at distance s from its centre (s in [-r, r]).
double segment_share(double s, double r)
{
  const double t = std::min(1.0, std::max(-1.0, s / r));
  if (t < 0) return 1.0 - segment_share(-s, r);
  return (1.0 - t) * (1.0 - t) * (2.0 + t) / 4.0;
}

struct Sweep {
  std::vector<double> s, share;    // centre's distance below the face, share beyond it
};

// The sphere's centre swept along `axis` from r below the face between cells 2 and 3 to r
// above it (n points at the midpoints of equal steps), mid-cell along the other two axes.
Sweep sweep(int axis, double r, int n)
{
  auto model = make_void_fraction("divided");
  const double face = kGrid.lo[axis] + 3 * kGrid.h(axis);
  int up[3] = {2, 2, 2};
  up[axis] = 3;
  const std::size_t upper = kGrid.index(up[0], up[1], up[2]);
  Sweep out;
  for (int k = 0; k < n; ++k) {
    const double s = -r + (k + 0.5) * 2 * r / n;    // centre at face - s: s > 0 below the face
    double x[3] = {kGrid.centre(0, 2), kGrid.centre(1, 2), kGrid.centre(2, 2)};
    x[axis] = face - s;
    ParticleCellWeights w;
    model->map(kGrid, 1, x, &r, w);
    double beyond = 0, total = 0;
    for (std::size_t e = 0; e < w.cell.size(); ++e) {
      total += w.weight[e];
      if (w.cell[e] == upper) beyond += w.weight[e];
    }
    EXPECT_NEAR(total, 1.0, 1e-14);
    out.s.push_back(s);
    out.share.push_back(beyond);
  }
  return out;
}

}    // namespace

TEST(VoidFractionDivided, ShareBeyondAFaceHasTheMomentsOfTheSphere)
{
  const double r = 1.5e-3;
  const int n = 6000;
  for (int axis = 0; axis < 3; ++axis) {
    const Sweep sw = sweep(axis, r, n);
    const double ds = 2 * r / n;
    double first = 0, second = 0, first_exact = 0, second_exact = 0;
    for (int k = 0; k < n; ++k) {
      first += sw.share[k] * ds;
      second += 2 * sw.s[k] * sw.share[k] * ds;
      first_exact += segment_share(sw.s[k], r) * ds;
      second_exact += 2 * sw.s[k] * segment_share(sw.s[k], r) * ds;
    }
    // share(s) is the part of the volume with x > s (x measured from the centre towards the
    // face): its integral is r + <x> = r, and the integral of 2 s share(s) is <x^2> - r^2,
    // with <x^2> = r^2/5 for a ball
    const double mean_sq = r * r + second;
    std::printf("axis %d: integral of the share %.6f r (closed form %.6f r), <x^2> %.5f r^2 "
                "(closed form 0.2, the midpoint sum of it %.5f)\n",
                axis, first / r, first_exact / r, mean_sq / (r * r), (r * r + second_exact) / (r * r));
    EXPECT_NEAR(first / r, 1.0, 1e-3) << "axis " << axis;
    // The 28 pieces at their shells' median-volume radii: <x^2> = 0.2034 r^2, 1.7 % above the ball's.
    EXPECT_NEAR(mean_sq / (r * r), 0.2, 0.2 * 0.025) << "axis " << axis << ": the pieces sit at the wrong radii";
  }
}

// Pointwise: the share is within 3.5/28 of the segment's (the samples' spread along an axis
// differs from axis to axis: 3.1 pieces at most along z, 2 along x), the share is
// monotone in the centre's position, 0 with the sphere wholly below the face and 1 above it,
// and 1/2 with the centre on the face.
TEST(VoidFractionDivided, ShareBeyondAFaceFollowsTheSphericalSegment)
{
  const double r = 1.5e-3;
  const int n = 3000;
  for (int axis = 0; axis < 3; ++axis) {
    const Sweep sw = sweep(axis, r, n);
    double worst = 0, rms = 0;
    for (int k = 0; k < n; ++k) {
      const double exact = segment_share(sw.s[k], r);
      worst = std::max(worst, std::abs(sw.share[k] - exact));
      rms += (sw.share[k] - exact) * (sw.share[k] - exact) / n;
      if (k > 0) EXPECT_LE(sw.share[k], sw.share[k - 1] + 1e-15) << "axis " << axis << ": not monotone";
    }
    rms = std::sqrt(rms);
    std::printf("axis %d: share against the segment: largest difference %.4f (%.2f pieces), rms %.4f\n", axis,
                worst, worst * 28, rms);
    EXPECT_LE(worst, 3.5 / 28) << "axis " << axis;
    EXPECT_LE(rms, 0.04) << "axis " << axis;
    // wholly beyond the face at s = -r, wholly before it at s = r (the samples lie inside r)
    EXPECT_EQ(sw.share.front(), 1.0);
    EXPECT_EQ(sw.share.back(), 0.0);
  }
}
