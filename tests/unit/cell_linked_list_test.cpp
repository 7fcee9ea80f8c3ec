// Cell-linked-list neighbour pairs against brute force (docs/physics/neighbours.md 4.8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "flumen/cell_linked_list.hpp"
#include "flumen/error.hpp"
#include "flumen/kernel.hpp"
#include "flumen/kernel_row.hpp"
#include "flumen/types.hpp"

namespace flumen {
namespace {

// A kernel that returns r itself as W, so the cached values can be checked.
class DistanceKernel final : public Kernel {
 public:
  double support_factor() const override { return 1; }
  double value(double r, double) const override { return r; }
  double gradient_factor(double, double) const override { return -1; }
  void evaluate(std::span<const double> r, double, std::span<double> w,
                std::span<double> f) const override {
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double rk = r[k];
      w[k] = rk;
      f[k] = -1;
    }
  }
};

template <int D>
std::vector<Vec<D>> random_points(std::size_t n, double extent, double radius, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, extent);
  std::vector<Vec<D>> x(n);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = u(rng);
  // Pairs exactly at the support radius along an axis (exactly representable), and duplicates.
  for (std::size_t k = 0; k + 1 < n / 10; k += 2) {
    x[k + 1] = x[k];
    x[k + 1][0] = x[k][0] + radius;
  }
  x[n - 1] = x[n - 2];
  return x;
}

// Every particle's neighbours in nl equal the brute-force set {j != i : r_ij <= radius},
// once each, with w = r_ij (DistanceKernel); counts the pairs at exactly the radius.
template <int D>
void expect_brute_force_neighbours(const std::vector<Vec<D>>& x, double radius,
                                   const NeighbourList& nl, std::size_t& at_radius) {
  at_radius = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::set<std::uint32_t> brute;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (j != i && (x[i] - x[j]).squaredNorm() <= radius * radius) {
        brute.insert(static_cast<std::uint32_t>(j));
        if ((x[i] - x[j]).squaredNorm() == radius * radius) ++at_radius;
      }
    std::set<std::uint32_t> found(nl.j.begin() + nl.begin(i), nl.j.begin() + nl.end(i));
    ASSERT_EQ(found.size(), nl.end(i) - nl.begin(i)) << "duplicate pair for particle " << i;
    ASSERT_EQ(found, brute) << "particle " << i;
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k)
      ASSERT_EQ(nl.w[k], (x[i] - x[nl.j[k]]).norm()) << "particle " << i;
  }
}

template <int D>
void check_against_brute_force(unsigned seed) {
  // Given random particles in a box (with pairs at exactly r = radius and a duplicate),
  const double radius = 0.125, extent = 1.0;
  const auto x = random_points<D>(D == 2 ? 3000 : 4000, extent, radius, seed);
  CellLinkedList<D> cells;
  cells.configure(Vec<D>::Constant(-0.2), Vec<D>::Constant(1.4), radius);
  // When the list is built,
  cells.build(x);
  NeighbourList nl;
  DistanceKernel kernel;
  cells.find_neighbours(x, radius, kernel, 1.0, nl);
  // Then every particle's neighbours equal the brute-force set {j != i : r_ij <= radius}.
  std::size_t at_radius = 0;
  expect_brute_force_neighbours<D>(x, radius, nl, at_radius);
  EXPECT_GT(at_radius, 10u) << "the set must contain pairs exactly at the support radius";
  // And the order is a permutation sorted by cell.
  auto order = cells.order();
  std::vector<std::uint32_t> sorted(order.begin(), order.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
}

TEST(CellLinkedList, MatchesBruteForce2D) {
  check_against_brute_force<2>(1);
}
TEST(CellLinkedList, MatchesBruteForce3D) {
  check_against_brute_force<3>(2);
}

TEST(CellLinkedList, ParticlesOutsideTheBoxAreBinnedAtTheEdge) {
  // Given a particle beyond the configured box, binning must not fail or lose it.
  std::vector<Vec<2>> x = {Vec<2>(0.5, 0.5), Vec<2>(5.0, -3.0), Vec<2>(0.55, 0.5)};
  CellLinkedList<2> cells;
  cells.configure(Vec<2>(0, 0), Vec<2>(1, 1), 0.1);
  cells.build(x);
  NeighbourList nl;
  DistanceKernel kernel;
  cells.find_neighbours(x, 0.1, kernel, 1.0, nl);
  EXPECT_EQ(nl.end(0) - nl.begin(0), 1u);
  EXPECT_EQ(nl.end(1) - nl.begin(1), 0u);
}

template <int D>
void check_periodic_against_brute_force(const std::array<double, 3>& period, unsigned seed) {
  // Given random particles in [0, L)^d with some axes periodic (L = 1, a period of 8
  // supports that is not a multiple of the cell: 0.98 / 0.12),
  const double radius = 0.12, L = 0.98;
  auto x = random_points<D>(D == 2 ? 3000 : 4000, L, radius, seed);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = std::min(p[k], std::nextafter(L, 0.0));
  CellLinkedList<D> cells;
  cells.configure(Vec<D>::Zero(), Vec<D>::Constant(L), radius, period);
  // When the list is built,
  cells.build(x);
  NeighbourList nl;
  DistanceKernel kernel;
  cells.find_neighbours(x, radius, kernel, 1.0, nl);
  // Then the neighbours are those of the minimum-image distance, each once, and the
  // pair displacement is the minimum image of x_i - x_j.
  SceneConstants c;
  c.period = period;
  std::size_t across = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::set<std::uint32_t> brute;
    for (std::size_t j = 0; j < x.size(); ++j) {
      Vec<D> d = x[i] - x[j];
      c.minimum_image(d);
      if (j != i && d.squaredNorm() <= radius * radius) brute.insert(static_cast<std::uint32_t>(j));
    }
    std::set<std::uint32_t> found(nl.j.begin() + nl.begin(i), nl.j.begin() + nl.end(i));
    ASSERT_EQ(found.size(), nl.end(i) - nl.begin(i)) << "duplicate pair for particle " << i;
    ASSERT_EQ(found, brute) << "particle " << i;
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      Vec<D> d = x[i] - x[nl.j[k]];
      c.minimum_image(d);
      const Vec<D> e = nl.displacement(std::span<const Vec<D>>(x), i, k);
      ASSERT_LT((e - d).norm(), 1e-12) << "particle " << i;
      ASSERT_NEAR(nl.w[k], d.norm(), 1e-12);
      across += (x[i] - x[nl.j[k]]).norm() > radius;
    }
  }
  EXPECT_GT(across, 100u) << "the set must contain pairs across the period";
}

TEST(CellLinkedList, PeriodicAxesMatchMinimumImageBruteForce) {
  check_periodic_against_brute_force<2>({0.98, 0, 0}, 3);
  check_periodic_against_brute_force<2>({0.98, 0.98, 0}, 4);
  check_periodic_against_brute_force<3>({0, 0.98, 0}, 5);
  check_periodic_against_brute_force<3>({0.98, 0.98, 0.98}, 6);
}

TEST(CellLinkedList, ADenseClusterKeepsEveryPair) {
  // Given 700 particles within one support of each other (more neighbours than the fill
  // pass's buffer of 256 candidates) beside a sparse lattice,
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 0.04);
  std::vector<Vec<2>> x;
  for (int k = 0; k < 700; ++k) x.emplace_back(0.5 + u(rng), 0.5 + u(rng));
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 10; ++b) x.emplace_back(0.05 + 0.1 * a, 0.05 + 0.1 * b);
  CellLinkedList<2> cells;
  cells.configure(Vec<2>(0, 0), Vec<2>(1, 1), 0.1);
  cells.build(x);
  NeighbourList nl;
  DistanceKernel kernel;
  cells.find_neighbours(x, 0.1, kernel, 1.0, nl);
  // Then each particle has exactly its brute-force neighbours, with their distances.
  std::size_t at_radius = 0;
  expect_brute_force_neighbours<2>(x, 0.1, nl, at_radius);
  EXPECT_GE(nl.end(0) - nl.begin(0), 699u);
}

TEST(CellLinkedList, KeptDisplacementsAreRenewedWithTheList) {
  // Given a list that keeps x_ij (dual time stepping) in a doubly periodic box,
  const double radius = 0.12, L = 0.98;
  auto x = random_points<2>(2000, L, radius, 9);
  for (auto& p : x)
    for (int k = 0; k < 2; ++k) p[k] = std::min(p[k], std::nextafter(L, 0.0));
  CellLinkedList<2> cells;
  cells.configure(Vec<2>::Zero(), Vec<2>::Constant(L), radius, {L, L, 0});
  cells.build(x);
  NeighbourList nl;
  DistanceKernel kernel;
  nl.frozen.assign(1, 0.0);  // non-empty: the list keeps displacements
  const auto check = [&](const char* when) {
    // Then the kept x_ij of every pair is bitwise the one computed from the positions.
    ASSERT_GE(nl.frozen.size(), 2 * nl.pair_count()) << when;
    NeighbourList live = nl;
    live.frozen.clear();
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const Vec<2> kept = nl.displacement(std::span<const Vec<2>>(x), i, k);
        const Vec<2> from_x = live.displacement(std::span<const Vec<2>>(x), i, k);
        ASSERT_EQ(kept[0], from_x[0]) << when << ", particle " << i;
        ASSERT_EQ(kept[1], from_x[1]) << when << ", particle " << i;
      }
  };
  // When the list is built, and when its pairs are refreshed after a move,
  cells.find_neighbours(x, radius, kernel, 1.0, nl);
  check("after the build");
  for (auto& p : x) p += Vec<2>(1e-3, -2e-3);
  CellLinkedList<2>::refresh_pairs(x, kernel, 1.0, nl);
  check("after the refresh");
}

// W = (1 - r)^4 (1 + 4 r) for r < 1 (Wendland C2's shape, h = 1): values that vary along
// r, so that a difference in r shows in W and F.
class ShapeKernel final : public Kernel {
 public:
  double support_factor() const override { return 1; }
  double value(double r, double) const override {
    return r < 1 ? std::pow(1 - r, 4) * (1 + 4 * r) : 0;
  }
  double gradient_factor(double r, double) const override {
    return r < 1 ? -20 * std::pow(1 - r, 3) : 0;
  }
  void evaluate(std::span<const double> r, double h, std::span<double> w,
                std::span<double> f) const override {
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double rk = r[k];
      w[k] = value(rk, h);
      f[k] = gradient_factor(rk, h);
    }
  }
};

// A list that keeps only its pairs (kernel_values "computed") gives through KernelRow the
// W and F that the list storing them holds: bitwise without periodic images, after the
// build, after a refresh, and after the particles have moved on since the renewal; rows
// nest.
void expect_computed_rows_equal_stored(const std::array<double, 3>& period) {
  const double radius = 0.12, L = 0.98;
  auto x = random_points<2>(2000, L, radius, 11);
  for (auto& p : x)
    for (int k = 0; k < 2; ++k) p[k] = std::min(p[k], std::nextafter(L, 0.0));
  CellLinkedList<2> cells;
  cells.configure(Vec<2>::Zero(), Vec<2>::Constant(L), radius, period);
  cells.build(x);
  ShapeKernel kernel;
  NeighbourList stored, computed;
  computed.computed_kernel_values = true;
  const bool periodic = period[0] > 0 || period[1] > 0;
  const double tol = periodic ? 1e-12 : 0.0;  // one rounding of r across a period
  auto check = [&](const char* when) {
    ASSERT_EQ(computed.j, stored.j) << when;
    EXPECT_TRUE(computed.w.empty() && computed.f.empty()) << when;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const KernelRow row(computed, i);
      for (std::size_t k = computed.begin(i); k < computed.end(i); ++k) {
        {  // a nested row (of the neighbour) leaves this one as it was
          const std::uint32_t j = computed.j[k];
          const KernelRow inner(computed, j);
          if (computed.end(j) > computed.begin(j)) {
            ASSERT_NEAR(inner.w(computed.begin(j)), stored.w[stored.begin(j)], tol) << when;
          }
        }
        ASSERT_NEAR(row.w(k), stored.w[k], tol) << when << ", particle " << i;
        ASSERT_NEAR(row.f(k), stored.f[k], 20 * tol) << when << ", particle " << i;
      }
    }
  };
  cells.find_neighbours(x, radius, kernel, 1.0, stored);
  cells.find_neighbours(x, radius, kernel, 1.0, computed);
  check("after the build");
  for (auto& p : x) p += Vec<2>(1e-3, -2e-3);
  CellLinkedList<2>::refresh_pairs(x, kernel, 1.0, stored);
  CellLinkedList<2>::refresh_pairs(x, kernel, 1.0, computed);
  check("after the refresh");
  for (auto& p : x) p += Vec<2>(-4e-3, 1e-3);  // moved on: rows stay those of the renewal
  check("after a move without renewal");
}

TEST(CellLinkedList, ComputedKernelValuesEqualTheStoredOnes) {
  expect_computed_rows_equal_stored({0, 0, 0});
}

TEST(CellLinkedList, ComputedKernelValuesEqualTheStoredOnesAcrossAPeriod) {
  expect_computed_rows_equal_stored({0.98, 0.98, 0});
}

TEST(CellLinkedList, RefusesAPeriodShorterThanThreeSupports) {
  CellLinkedList<2> cells;
  EXPECT_THROW(cells.configure(Vec<2>(0, 0), Vec<2>(0.3, 1), 0.12, {0.3, 0, 0}), InputError);
}

}  // namespace
}  // namespace flumen
