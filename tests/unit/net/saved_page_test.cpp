// The saved page's parts that need no server: base64, and which modules it takes from a web
// root (the entry and what it imports, transitively; a missing one or one outside the root is
// an error naming it). The whole page through a real server: tests/integration/saved_page_test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "net/saved_page.hpp"

namespace litstream::net {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes(std::string_view s) { return {s.begin(), s.end()}; }

TEST(SavedPage, Base64AsRfc4648) {
  EXPECT_EQ(base64(bytes("")), "");
  EXPECT_EQ(base64(bytes("f")), "Zg==");
  EXPECT_EQ(base64(bytes("fo")), "Zm8=");
  EXPECT_EQ(base64(bytes("foo")), "Zm9v");
  EXPECT_EQ(base64(bytes("foob")), "Zm9vYg==");
  EXPECT_EQ(base64(bytes("fooba")), "Zm9vYmE=");
  EXPECT_EQ(base64(bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(base64({0x00, 0xff, 0xfe}), "AP/+");
}

class SavedPageWebRoot : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("litstream-saved-page-" + std::to_string(::getpid()));
    fs::create_directories(root_ / "js/render");
    fs::create_directories(root_ / "js/saved-page");
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const std::string& path, const std::string& text) {
    std::ofstream(root_ / path) << text;
  }
  fs::path root_;
};

TEST_F(SavedPageWebRoot, ModulesAreTheEntryAndWhatItImports) {
  write("js/saved-page/main.js",
        "import { a } from '../render/a.js';\nimport {\n  b,\n} from \"../render/b.js\";\n"
        "// import('./not-a-static-import.js') in a comment is not followed\n");
  write("js/render/a.js", "import { b } from './b.js';\nexport const a = b;\n");
  write("js/render/b.js", "export const b = 1;\n");
  write("js/render/unused.js", "export const c = 2;\n");
  const auto modules = page_modules(root_, "js/saved-page/main.js");
  std::vector<std::string> names;
  for (const auto& [name, _] : modules.items()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"js/render/a.js", "js/render/b.js",
                                             "js/saved-page/main.js"}));
  EXPECT_EQ(modules["js/render/b.js"], "export const b = 1;\n");
}

TEST_F(SavedPageWebRoot, AMissingModuleOrOneOutsideTheRootIsAnError) {
  write("js/saved-page/main.js", "import { a } from '../render/gone.js';\n");
  EXPECT_THROW(
      {
        try {
          page_modules(root_, "js/saved-page/main.js");
        } catch (const SavedPageError& e) {
          EXPECT_NE(std::string(e.what()).find("js/render/gone.js"), std::string::npos) << e.what();
          throw;
        }
      },
      SavedPageError);
  write("js/saved-page/main.js", "import { a } from '../../../etc/passwd.js';\n");
  EXPECT_THROW(page_modules(root_, "js/saved-page/main.js"), SavedPageError);
}

}  // namespace
}  // namespace litstream::net
