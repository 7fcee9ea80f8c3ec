// Particle store: registered columns and permutation of every column.
#include <gtest/gtest.h>

#include "flumen/particle_store.hpp"

namespace flumen {
namespace {

TEST(ParticleStore, RegisteredColumnsExistOnlyWhenAsked) {
  ParticleStore<2> p;
  p.resize(4);
  EXPECT_FALSE(p.has_field("viscous_rate"));
  const auto f = p.add_scalar("viscous_rate", "test", 1.5);
  EXPECT_TRUE(p.has_field("viscous_rate"));
  EXPECT_EQ(p.add_scalar("viscous_rate", "other").index, f.index);
  EXPECT_DOUBLE_EQ(p.scalar(f)[3], 1.5);
  EXPECT_THROW(p.add_vector("viscous_rate", "test"), std::exception);
}

TEST(ParticleStore, PermuteMovesEveryColumnTogether) {
  ParticleStore<3> p;
  p.resize(5);
  const auto extra = p.add_vector("extra", "test");
  for (std::size_t i = 0; i < 5; ++i) {
    p.id()[i] = 100 + i;
    p.density()[i] = 1000 + i;
    p.position()[i] = Vec<3>(i, 2.0 * i, 3.0 * i);
    p.vector(extra)[i] = Vec<3>::Constant(double(i));
    p.kind()[i] = static_cast<std::uint8_t>(i % 2);
  }
  const std::vector<std::uint32_t> order = {4, 2, 0, 1, 3};
  p.permute(order);
  for (std::size_t i = 0; i < 5; ++i) {
    const double o = order[i];
    EXPECT_EQ(p.id()[i], 100 + order[i]);
    EXPECT_DOUBLE_EQ(p.density()[i], 1000 + o);
    EXPECT_DOUBLE_EQ(p.position()[i][1], 2 * o);
    EXPECT_DOUBLE_EQ(p.vector(extra)[i][2], o);
    EXPECT_EQ(p.kind()[i], order[i] % 2);
  }
}

}  // namespace
}  // namespace flumen
