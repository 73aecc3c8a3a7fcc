// Tokens: SHA-256 against the FIPS 180-2 test vectors, salted hashes that match only their
// token, hex round trips; and the frame budget's fair share among rooms.
#include <gtest/gtest.h>

#include "params/param_table.hpp"
#include "stream/metrics.hpp"
#include "stream/room_registry.hpp"
#include "stream/token.hpp"

namespace litstream::stream {
namespace {

std::string hex(const Digest& d) { return to_hex(d.data(), d.size()); }

TEST(Token, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(hex(sha256("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex(sha256("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex(sha256("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex(sha256(std::string(1000000, 'a'))),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Token, SaltedHashMatchesOnlyItsToken) {
  const TokenHash h = hash_token("class-7b");
  EXPECT_TRUE(token_matches(h, "class-7b"));
  EXPECT_FALSE(token_matches(h, "class-7c"));
  EXPECT_FALSE(token_matches(h, "class-7"));
  EXPECT_FALSE(token_matches(h, ""));
  EXPECT_FALSE(token_matches(h, "class-7b "));
  const TokenHash again = hash_token("class-7b");
  EXPECT_NE(h.salt, again.salt) << "every hash gets its own salt";
  EXPECT_NE(h.hash, again.hash);
  Salt salt{};
  ASSERT_TRUE(from_hex(to_hex(h.salt.data(), h.salt.size()), salt));
  EXPECT_EQ(salt, h.salt);
  EXPECT_FALSE(from_hex("abc", salt));
  EXPECT_FALSE(from_hex(std::string(32, 'g'), salt));
}

struct Viewer : Subscriber {
  void on_frame(FramePtr) override {}
  void on_params(ParamsStatePtr) override {}
};

TEST(FrameBudget, RoomsAskingLessKeepTheirRateTheOthersShareTheRest) {
  params::ParamTable table;
  Metrics metrics;
  RegistryOptions o;
  o.frame_budget = 30.0;
  RoomRegistry rooms(table, metrics, 8, {}, o);
  std::vector<std::shared_ptr<Viewer>> viewers;
  const auto watch = [&](const std::string& name, int fps) {
    auto room = rooms.get_or_create(name).room;
    room->update([&](const params::Params& p) {
      auto q = p;
      q.stream.fps = fps;
      return q;
    });
    viewers.push_back(std::make_shared<Viewer>());
    room->subscribe(viewers.back());
    return room;
  };
  const auto slow = watch("slow", 6);
  const auto fast = watch("fast", 60);
  const auto mid = watch("mid", 30);
  EXPECT_EQ(slow->fps_cap(), 0.0);          // 6 < 30/3: not capped
  EXPECT_DOUBLE_EQ(fast->fps_cap(), 12.0);  // (30 - 6) / 2
  EXPECT_DOUBLE_EQ(mid->fps_cap(), 12.0);
  EXPECT_EQ(metrics.rooms_throttled.load(), 2);
  slow->unsubscribe(viewers[0].get());  // gone: its share goes to the others
  EXPECT_DOUBLE_EQ(fast->fps_cap(), 15.0);
  EXPECT_DOUBLE_EQ(mid->fps_cap(), 15.0);
}

}  // namespace
}  // namespace litstream::stream
