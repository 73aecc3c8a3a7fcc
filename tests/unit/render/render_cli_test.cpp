// `litstream render` as a user runs it: the real binary writes a valid PNG or JPEG of the
// requested size, the same bytes every run; bad params or a bad file name exit with code 2.
#include <gtest/gtest.h>

#include <png.h>
#include <sys/wait.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

const std::filesystem::path kDir =
    std::filesystem::temp_directory_path() / ("litstream-cli-" + std::to_string(::getpid()));

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args, const std::string& env = "") {
  std::filesystem::create_directories(kDir);
  const std::string command =
      env + " " + std::string(LITSTREAM_BINARY) + " render " + args + " 2>&1";
  Result r{-1, {}};
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::vector<unsigned char> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string write_params(const std::string& name, const std::string& json) {
  std::filesystem::create_directories(kDir);
  const auto file = kDir / name;
  std::ofstream(file) << json;
  return file.string();
}

TEST(RenderCli, WritesAValidPngOfTheRequestedSize) {
  const auto out = kDir / "frame.png";
  const Result r = run("--out " + out.string() + " --width 200 --height 150 --time 1.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, out.c_str())) << image.message;
  EXPECT_EQ(image.width, 200u);
  EXPECT_EQ(image.height, 150u);
  image.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) << image.message;
  // Not a blank picture: many sampled pixels differ from the top-left corner (background).
  int distinct = 0;
  for (std::size_t i = 0; i < pixels.size(); i += 4 * 97) distinct += pixels[i] != pixels[0];
  EXPECT_GT(distinct, 20);
}

TEST(RenderCli, WritesAValidJpeg) {
  const auto out = kDir / "frame.jpg";
  const std::string params =
      write_params("sphere.json", R"({"model": "sphere", "stream": {"quality": 90}})");
  const Result r =
      run("--out " + out.string() + " --params " + params + " --width 320 --height 240");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto jpeg = read_bytes(out);
  ASSERT_GT(jpeg.size(), 1000u);
  EXPECT_EQ(jpeg[0], 0xFF);
  EXPECT_EQ(jpeg[1], 0xD8);
  tjhandle tj = tjInitDecompress();
  int w = 0, h = 0, sub = 0, cs = 0;
  EXPECT_EQ(tjDecompressHeader3(tj, jpeg.data(), jpeg.size(), &w, &h, &sub, &cs), 0);
  tjDestroy(tj);
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
}

TEST(RenderCli, SameParamsAndTimeGiveTheSameFileEveryRun) {
  const auto a = kDir / "a.png", b = kDir / "b.png";
  ASSERT_EQ(run("--out " + a.string() + " --width 160 --height 120 --time 2").exit_code, 0);
  ASSERT_EQ(run("--out " + b.string() + " --width 160 --height 120 --time 2").exit_code, 0);
  EXPECT_EQ(read_bytes(a), read_bytes(b));
  const auto c = kDir / "c.png";
  ASSERT_EQ(run("--out " + c.string() + " --width 160 --height 120 --time 2.5").exit_code, 0);
  EXPECT_NE(read_bytes(a), read_bytes(c));
}

TEST(RenderCli, BadParamsExitWithCode2NamingTheField) {
  const auto out = kDir / "bad.png";
  const std::string params = write_params("bad.json", R"({"material": {"shininess": 9999}})");
  Result r = run("--out " + out.string() + " --params " + params);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/material/shininess"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));

  r = run("--out " + out.string() + " --params " + write_params("typo.json", R"({"lihgt": {}})"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("lihgt"), std::string::npos) << r.output;

  r = run("--out " + out.string() + " --params " + write_params("broken.json", "{\"light\": "));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("malformed JSON"), std::string::npos) << r.output;

  // --width goes through the same validation as the file.
  r = run("--out " + out.string() + " --width 5000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/stream/width"), std::string::npos) << r.output;
}

TEST(RenderCli, UnknownExtensionAndMissingOutExitWithCode2) {
  Result r = run("--out " + (kDir / "frame.gif").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(".png"), std::string::npos) << r.output;
  r = run("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--params"), std::string::npos) << r.output;
}

}  // namespace

namespace {

// With no EGL vendor library at all (glvnd finds none), every path fails and each is listed.
TEST(RenderCli, NoEglAtAllListsEveryPathTried) {
  const Result r = run("--out " + (kDir / "none.png").string(),
                       "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no usable EGL display"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("EGL_EXT_platform_device"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("EGL_MESA_platform_surfaceless"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("default display"), std::string::npos) << r.output;
}

TEST(RenderCli, LogsTheEglPathAndRenderer) {
  const Result r = run("--out " + (kDir / "log.png").string() + " --width 64 --height 64");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("EGL path: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GL_RENDERER: "), std::string::npos) << r.output;
}

}  // namespace
