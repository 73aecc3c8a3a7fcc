// Which pages may change state: same origin by Host, --allow-origin entries, "null", "*".
#include "net/origin_policy.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace litstream::net {
namespace {

using V = OriginPolicy::Verdict;

TEST(OriginPolicy, SameOriginIsTheHostHeader) {
  const OriginPolicy p;
  EXPECT_EQ(p.check(std::nullopt, "127.0.0.1:8080"), V::NoOrigin);
  EXPECT_EQ(p.check("http://127.0.0.1:8080", "127.0.0.1:8080"), V::SameOrigin);
  EXPECT_EQ(p.check("http://LocalHost:8080", "localhost:8080"), V::SameOrigin);
  EXPECT_EQ(p.check("http://class.example", "class.example:80"), V::SameOrigin);
  // Behind a TLS proxy that passes Host: the page is https, the server hears http.
  EXPECT_EQ(p.check("https://class.example", "class.example"), V::SameOrigin);
  EXPECT_EQ(p.check("http://[::1]:8080", "[::1]:8080"), V::SameOrigin);
  EXPECT_EQ(p.check("http://127.0.0.1:8081", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("http://evil.example", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("http://127.0.0.1.evil.example:8080", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("http://127.0.0.1:8080", ""), V::Refused)
      << "no Host: nothing to be the same as";
  EXPECT_EQ(p.check("null", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("file://", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("http://127.0.0.1:8080/path", "127.0.0.1:8080"), V::Refused) << "not an origin";
  EXPECT_EQ(p.check("http://user@127.0.0.1:8080", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("", "127.0.0.1:8080"), V::Refused);
}

TEST(OriginPolicy, ListedOriginsAreCanonical) {
  const OriginPolicy p({"https://Lecture.Example:443/", "http://slides.example:8000", "null"});
  EXPECT_EQ(p.allowed(), (std::vector<std::string>{"https://lecture.example",
                                                   "http://slides.example:8000", "null"}));
  EXPECT_EQ(p.check("https://lecture.example", "127.0.0.1:8080"), V::Allowed);
  EXPECT_EQ(p.check("https://LECTURE.example:443", "127.0.0.1:8080"), V::Allowed);
  EXPECT_EQ(p.check("http://lecture.example", "127.0.0.1:8080"), V::Refused) << "scheme counts";
  EXPECT_EQ(p.check("http://slides.example:8000", "127.0.0.1:8080"), V::Allowed);
  EXPECT_EQ(p.check("http://slides.example:8001", "127.0.0.1:8080"), V::Refused);
  EXPECT_EQ(p.check("null", "127.0.0.1:8080"), V::Allowed);
}

TEST(OriginPolicy, AnyAllowsEveryPage) {
  const OriginPolicy p({"*"});
  EXPECT_TRUE(p.allows_any());
  EXPECT_EQ(p.check("http://evil.example", "127.0.0.1:8080"), V::Allowed);
  EXPECT_EQ(p.check("null", "127.0.0.1:8080"), V::Allowed);
  EXPECT_EQ(p.check("http://127.0.0.1:8080", "127.0.0.1:8080"), V::SameOrigin);
}

TEST(OriginPolicy, MalformedEntriesAreRefusedWithTheReason) {
  for (const char* bad : {"lecture.example", "ftp://a.example", "https://a.example/path",
                          "https://", "https://a.example:99999", "https://a b", "https://[::1"}) {
    try {
      OriginPolicy p({bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace litstream::net
