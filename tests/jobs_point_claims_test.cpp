// Claims on map points (jobs/point_claims.hpp): one holder at a time, released on release()
// or with the holder (flock is per open file description, so two PointClaims of one process
// contend like two processes).
#include <unistd.h>

#include "jobs/point_claims.hpp"
#include "test_util.hpp"

namespace {

using taifun::study::PointClaims;
using taifun::test::TempDir;

TEST(StudyPointClaims, OneHolderAtATime) {
  TempDir tmp;
  auto a = std::make_unique<PointClaims>(tmp.dir.string());
  PointClaims b(tmp.dir.string());
  EXPECT_TRUE(a->try_claim("k1"));
  EXPECT_TRUE(a->try_claim("k1")) << "a claim held is held";
  EXPECT_FALSE(b.try_claim("k1")) << "held by a";
  EXPECT_EQ(b.holder("k1"), static_cast<long>(::getpid()));
  EXPECT_TRUE(b.try_claim("k2"));
  EXPECT_FALSE(a->try_claim("k2"));
  a->release("k1");
  EXPECT_TRUE(b.try_claim("k1")) << "released";
  b.release("k1");
  EXPECT_TRUE(a->try_claim("k1"));
  a.reset();  // the holder goes away: its claims with it
  EXPECT_TRUE(b.try_claim("k1"));
  EXPECT_TRUE(std::filesystem::exists(tmp / ".k1.lock"));
}

TEST(StudyPointClaims, AFolderWithoutLocksClaimsEverything) {
  PointClaims c("/nonexistent/folder");
  EXPECT_TRUE(c.try_claim("k")) << "no lock file possible: compute it, as without claims";
}

}  // namespace
