#include "io/gdal_util.h"

#include <cpl_error.h>
#include <gtest/gtest.h>

namespace citymorph::io {
namespace {

TEST(GdalMessages, CollectsWhatGdalSaysWhileAliveAndForgetsWhatWasTaken) {
  ensure_gdal();
  {
    GdalMessages messages;
    EXPECT_TRUE(messages.empty());
    CPLError(CE_Warning, CPLE_AppDefined, "first");
    CPLError(CE_Failure, CPLE_AppDefined, "second");
    EXPECT_FALSE(messages.empty());
    const std::string said = messages.take();
    EXPECT_NE(said.find("first"), std::string::npos) << said;
    EXPECT_NE(said.find("; "), std::string::npos) << said;
    EXPECT_NE(said.find("second"), std::string::npos) << said;
    EXPECT_TRUE(messages.empty());
    EXPECT_EQ(messages.take(), "");
  }
  // Nested collectors: the inner one hears what is said while it lives, the outer one the rest.
  GdalMessages outer;
  {
    GdalMessages inner;
    CPLError(CE_Warning, CPLE_AppDefined, "inside");
    EXPECT_NE(inner.take().find("inside"), std::string::npos);
  }
  EXPECT_TRUE(outer.empty());
  CPLError(CE_Warning, CPLE_AppDefined, "outside");
  EXPECT_NE(outer.take().find("outside"), std::string::npos);
}

}  // namespace
}  // namespace citymorph::io
