// LITSTREAM_FAULT_INJECT: what it accepts, what it refuses, and that each fault fires exactly
// as often as asked.
#include <gtest/gtest.h>

#include "stream/fault_injection.hpp"

namespace litstream::stream {
namespace {

TEST(FaultInjection, ContextLossFiresOnceAfterNFrames) {
  auto f = FaultInjection::parse("context-lost-after:3");
  EXPECT_TRUE(f.active());
  EXPECT_FALSE(f.lose_context_now());
  EXPECT_FALSE(f.lose_context_now());
  EXPECT_FALSE(f.lose_context_now());
  EXPECT_TRUE(f.lose_context_now());  // the 4th frame
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(f.lose_context_now());
  EXPECT_FALSE(f.fail_recreate_now());
}

TEST(FaultInjection, RecreateFailuresAreCounted) {
  auto f = FaultInjection::parse("context-lost-after:0,recreate-fails:2");
  EXPECT_NE(f.describe().find("2 renderer rebuilds"), std::string::npos) << f.describe();
  EXPECT_TRUE(f.lose_context_now());
  EXPECT_TRUE(f.fail_recreate_now());
  EXPECT_TRUE(f.fail_recreate_now());
  EXPECT_FALSE(f.fail_recreate_now());
}

TEST(FaultInjection, NothingSetIsInactive) {
  auto f = FaultInjection::parse("");
  EXPECT_FALSE(f.active());
  EXPECT_FALSE(f.lose_context_now());
  EXPECT_FALSE(f.fail_recreate_now());
  EXPECT_EQ(f.describe(), "none");
}

TEST(FaultInjection, RefusesWhatItDoesNotUnderstand) {
  for (const char* bad :
       {"context-lost", "context-lost-after:", "context-lost-after:-1", "context-lost-after:3x",
        "recreate-fails:many", "gpu-on-fire:1", "context-lost-after:1,,"}) {
    EXPECT_THROW(FaultInjection::parse(bad), std::invalid_argument) << bad;
  }
  try {
    FaultInjection::parse("gpu-on-fire:1");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gpu-on-fire"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("LITSTREAM_FAULT_INJECT"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace litstream::stream
