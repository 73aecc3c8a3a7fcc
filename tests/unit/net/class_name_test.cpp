// Which class a room belongs to (the unit of the teacher's actions and of a cluster's
// affinity), and which room each room's viewers are shown under the spotlights.
#include <gtest/gtest.h>

#include "stream/room_name.hpp"
#include "stream/spotlights.hpp"

namespace litstream::stream {
namespace {

TEST(ClassName, IsTheRoomNameUpToItsLastDashAndNumber) {
  EXPECT_EQ(class_of("physics-07"), "physics");
  EXPECT_EQ(class_of("year-2-b-12"), "year-2-b");
  EXPECT_EQ(class_of("p-001"), "p");
  EXPECT_EQ(class_of("default"), "");
  EXPECT_EQ(class_of("physics-a"), "") << "no number: no class";
  EXPECT_EQ(class_of("physics-"), "");
  EXPECT_EQ(class_of("-07"), "");
  EXPECT_EQ(class_of("42"), "");
  EXPECT_TRUE(valid_class_name("physics"));
  EXPECT_TRUE(valid_class_name(std::string(29, 'a')));
  EXPECT_FALSE(valid_class_name(std::string(30, 'a'))) << "no room left for -NN";
  EXPECT_FALSE(valid_class_name("Physics"));
  EXPECT_FALSE(valid_class_name(""));
}

TEST(Spotlights, AClassSpotlightWinsOverTheServersAndADeletedRoomEndsIt) {
  Spotlights s;
  EXPECT_EQ(s.for_room("physics-01"), "");
  s.set("", "default");
  EXPECT_EQ(s.for_room("physics-01"), "default");
  EXPECT_EQ(s.for_room("loner"), "default");
  s.set("physics", "physics-07");
  EXPECT_EQ(s.for_room("physics-01"), "physics-07");
  EXPECT_EQ(s.for_room("chem-01"), "default");
  EXPECT_EQ(s.of_class("physics"), "physics-07");
  EXPECT_TRUE(s.clear_room("physics-07"));
  EXPECT_EQ(s.for_room("physics-01"), "default");
  EXPECT_TRUE(s.clear(""));
  EXPECT_FALSE(s.clear(""));
  EXPECT_EQ(s.for_room("physics-01"), "");
  s.restore({{"physics", "physics-02"}, {"Bad Class", "x"}, {"chem", "NOT A ROOM"}});
  EXPECT_EQ(s.all().size(), 1u) << "what a saved file may not hold is dropped";
}

}  // namespace
}  // namespace litstream::stream
