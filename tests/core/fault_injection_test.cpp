#include "core/fault_injection.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace citymorph::fault_injection {
namespace {

TEST(FaultInjection, OnlyTheArmedSiteAndBuildingFail) {
  const std::vector<int> with{3, 7}, without{1, 2};
  EXPECT_NO_THROW(check(Site::repair_group, with));  // off unless armed
  arm_for_tests(Site::repair_group, 7);
  EXPECT_THROW(check(Site::repair_group, with), std::runtime_error);
  EXPECT_NO_THROW(check(Site::repair_group, without));
  EXPECT_NO_THROW(check(Site::solid, with));  // another site
  disarm_for_tests();
  EXPECT_NO_THROW(check(Site::repair_group, with));
}

}  // namespace
}  // namespace citymorph::fault_injection
