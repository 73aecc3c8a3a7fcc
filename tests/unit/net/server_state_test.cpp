// What handlers may do with the server's shared state, without a renderer or a socket: admit
// viewers within both limits, delete a room (its spotlight ends with it), and check tokens of
// open, protected and locked rooms. The renderer is never started: none of this draws.
#include <gtest/gtest.h>

#include "net/server_state.hpp"

namespace litstream::net {
namespace {

using Status = stream::RoomRegistry::Status;
using Access = ServerState::Access;

ServeConfig small_server() {
  ServeConfig cfg;
  cfg.max_viewers = 2;
  cfg.max_viewers_per_room = 1;
  return cfg;
}

TEST(ServerState, ViewersAreAdmittedWithinTheRoomAndServerLimits) {
  ServerState state(small_server());
  const auto a = state.create_room("a", std::nullopt).room;
  const auto b = state.create_room("b", std::nullopt).room;
  const auto c = state.create_room("c", std::nullopt).room;
  ASSERT_TRUE(a && b && c);

  EXPECT_EQ(state.try_add_viewer(*a), ServerState::Admit::Ok);
  EXPECT_EQ(state.try_add_viewer(*a), ServerState::Admit::RoomFull);  // one a room
  EXPECT_EQ(state.try_add_viewer(*b), ServerState::Admit::Ok);
  EXPECT_EQ(state.try_add_viewer(*c), ServerState::Admit::ServerFull);  // two in all
  EXPECT_EQ(state.metrics().refused[static_cast<int>(stream::Refusal::MaxViewersPerRoom)], 1u);
  EXPECT_EQ(state.metrics().refused[static_cast<int>(stream::Refusal::MaxViewers)], 1u);

  state.remove_viewer(*a);  // its slot, in the room and in the server, is free again
  EXPECT_EQ(state.try_add_viewer(*c), ServerState::Admit::Ok);
  EXPECT_EQ(state.try_add_viewer(*a), ServerState::Admit::ServerFull);
}

TEST(ServerState, ADeletedRoomTakesItsSpotlightWithIt) {
  ServerState state(small_server());
  ASSERT_TRUE(state.create_room("maths-1", std::nullopt).room);
  ASSERT_TRUE(state.create_room("maths-2", std::nullopt).room);
  state.spotlight("maths", std::string_view("maths-1"));
  state.spotlight("", std::string_view("maths-2"));
  ASSERT_EQ(state.spotlight_of("maths"), "maths-1");
  EXPECT_EQ(state.find_room("maths-2")->class_state().spotlight,
            "maths-1");  // the class's, not the server's

  EXPECT_EQ(state.delete_room("maths-1"), Status::Ok);
  EXPECT_FALSE(state.find_room("maths-1"));
  EXPECT_EQ(state.spotlight_of("maths"), std::nullopt);
  EXPECT_EQ(state.spotlight_of(""), "maths-2");  // a spotlight on another room stays
  EXPECT_EQ(state.find_room("maths-2")->class_state().spotlight, "maths-2");

  EXPECT_EQ(state.delete_room("maths-1"), Status::NotFound);
  EXPECT_EQ(state.delete_room("default"), Status::IsDefault);
}

TEST(ServerState, TokensOpenProtectedAndLockedRooms) {
  ServeConfig cfg;
  cfg.admin_token = stream::hash_token("teacher-secret");
  ServerState state(std::move(cfg));
  const auto open = state.create_room("open", std::nullopt).room;
  const auto mine = state.create_room("mine", stream::hash_token("student-secret")).room;
  ASSERT_TRUE(open && mine);

  EXPECT_EQ(state.write_access(*open, std::nullopt, "192.0.2.1").access, Access::Ok);
  EXPECT_EQ(state.write_access(*mine, std::nullopt, "192.0.2.1").access, Access::NoToken);
  EXPECT_EQ(state.write_access(*mine, "student-secret", "192.0.2.1").access, Access::Ok);
  EXPECT_EQ(state.write_access(*mine, "guess", "192.0.2.1").access, Access::WrongToken);
  const auto admin = state.write_access(*mine, "teacher-secret", "192.0.2.1");
  EXPECT_EQ(admin.access, Access::Ok);
  EXPECT_TRUE(admin.admin);

  mine->set_locked(true);  // locked: the teacher only
  EXPECT_EQ(state.write_access(*mine, "student-secret", "192.0.2.1").access, Access::Locked);
  EXPECT_EQ(state.write_access(*mine, "teacher-secret", "192.0.2.1").access, Access::Ok);
  EXPECT_EQ(state.token_access(*mine, "student-secret", "192.0.2.1").access, Access::Ok);

  EXPECT_EQ(state.admin_access(std::nullopt, "192.0.2.1").access, Access::NoToken);
  EXPECT_EQ(state.admin_access("student-secret", "192.0.2.1").access, Access::WrongToken);
  EXPECT_TRUE(state.admin_mode());
}

}  // namespace
}  // namespace litstream::net
