#include "conetrack/filter/particle_set.h"

#include <gtest/gtest.h>

#include <cmath>

#include "conetrack/core/error.h"

namespace conetrack::filter {
namespace {

TEST(ParticleSet, ResizeGivesZeroStatesAndUniformWeights) {
  ParticleSet p(4, 25, 10);
  EXPECT_EQ(p.size(), 10);
  EXPECT_EQ(p.latent_dim(), 4);
  EXPECT_EQ(p.num_dofs(), 25);
  EXPECT_EQ(p.latent.cols(), 10);
  EXPECT_EQ(p.poses.cols(), 10);
  EXPECT_TRUE(p.latent.isZero());
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(p.log_weights[i], -std::log(10.0));
  p.Check();
  p.Resize(2, 3, 0);
  EXPECT_EQ(p.size(), 0);
}

TEST(ParticleSet, SelectCopiesColumnsInOrderAndResetsWeights) {
  ParticleSet p(2, 3, 4);
  for (int i = 0; i < 4; ++i) {
    p.latent.col(i).setConstant(i);
    p.poses.col(i).setConstant(10 * i);
    p.log_weights[i] = -i;
  }
  // Indices such as (0, 0, 1) would be corrupted by an in-place copy.
  p.Select({0, 0, 1, 3, 3});
  ASSERT_EQ(p.size(), 5);
  const int expected[] = {0, 0, 1, 3, 3};
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(p.latent.col(k).isConstant(expected[k])) << k;
    EXPECT_TRUE(p.poses.col(k).isConstant(10 * expected[k])) << k;
    EXPECT_DOUBLE_EQ(p.log_weights[k], -std::log(5.0));
  }
  p.Check();
  // Reusing the same sizes keeps the storage (no allocation per call).
  ParticleSet q(2, 3, 4);
  q.Select({3, 2, 1, 0});
  const double* a = q.latent.data();
  q.Select({3, 2, 1, 0});
  const double* b = q.latent.data();
  q.Select({3, 2, 1, 0});
  EXPECT_EQ(q.latent.data(), a);  // the two buffers alternate
  EXPECT_NE(b, a);
}

TEST(ParticleSet, SelectRejectsBadIndicesAndInconsistentSets) {
  ParticleSet p(2, 3, 4);
  EXPECT_THROW(p.Select({0, 4}), InternalError);
  EXPECT_THROW(p.Select({-1}), InternalError);
  ParticleSet q(2, 3, 4);
  q.poses.resize(3, 5);
  EXPECT_THROW(q.Check(), InternalError);
}

}  // namespace
}  // namespace conetrack::filter
