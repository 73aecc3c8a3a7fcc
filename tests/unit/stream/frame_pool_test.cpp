// The frame-buffer pool: every buffer has one holder at a time, and a release of a buffer that
// is not held is a bug that must show, not a second holder.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "stream/frame_pool.hpp"

namespace litstream::stream {
namespace {

TEST(FramePool, HandsOutEachBufferOnceUntilReleased) {
  FramePool pool(3);
  std::set<int> held;
  for (int i = 0; i < 3; ++i) {
    const auto b = pool.acquire();
    ASSERT_TRUE(b);
    EXPECT_TRUE(held.insert(*b).second) << "buffer " << *b << " handed out twice";
  }
  EXPECT_FALSE(pool.available());
  EXPECT_FALSE(pool.acquire());
  pool.release(*held.begin());
  EXPECT_TRUE(pool.available());
  EXPECT_EQ(pool.acquire(), *held.begin());
}

TEST(FramePool, BuffersKeepTheirPixelsBetweenHolders) {
  FramePool pool(2);
  const int b = *pool.acquire();
  pool.at(b).pixels.assign(16, 7);
  pool.release(b);
  const int again = *pool.acquire();
  ASSERT_EQ(again, b);  // the last released is handed out first: its memory is warm
  EXPECT_EQ(pool.at(again).pixels.size(), 16u);
}

TEST(FramePool, ReleasingABufferNotHeldThrows) {
  FramePool pool(2);
  const int b = *pool.acquire();
  pool.release(b);
  EXPECT_THROW(pool.release(b), std::logic_error);
  EXPECT_THROW(pool.release(5), std::logic_error);
  EXPECT_THROW(pool.release(-1), std::logic_error);
}

}  // namespace
}  // namespace litstream::stream
