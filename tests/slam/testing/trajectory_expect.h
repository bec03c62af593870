#pragma once
// GoogleTest check shared by the lockstep determinism tests: two runs must
// give the same trajectory, bit for bit.

#include <vector>

#include <gtest/gtest.h>

#include "slam/core/sequence.h"

namespace ptisim::slam::testing {

// Same timestamps and bit-identical poses, frame by frame; at least
// `min_frames` of them.
inline void ExpectBitIdenticalTrajectories(const std::vector<StampedPose>& a,
                                           const std::vector<StampedPose>& b,
                                           size_t min_frames) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), min_frames);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    EXPECT_EQ(a[i].world_from_cam.translation, b[i].world_from_cam.translation) << i;
    EXPECT_EQ(a[i].world_from_cam.rotation.coeffs(),
              b[i].world_from_cam.rotation.coeffs())
        << i;
  }
}

}  // namespace ptisim::slam::testing
