// Generates textures/seigaiha.jpg: the blue-and-white seigaiha (青海波) wave pattern, 384x384,
// tileable, 3x3 supersampled. Not part of the build; to regenerate:
//   g++ -O2 textures/tools/make_seigaiha.cpp -lturbojpeg -o /tmp/make_seigaiha && /tmp/make_seigaiha textures/seigaiha.jpg
#include <turbojpeg.h>
#include <cmath>
#include <cstdio>
#include <vector>
int main(int, char** argv) {
  const int W = 384, H = 384; const double s = 64;  // cell width
  const double R = 0.5 * s * 1.0;
  std::vector<unsigned char> rgb(W * H * 3);
  auto colour = [&](double x, double y, double& r, double& g, double& b) {
    double best_d = -1; int best_row = -1;
    // rows drawn top to bottom, later rows cover earlier ones: keep the last containing circle
    for (int j = -2; j <= int(H / (s / 2)) + 2; ++j) {
      const double yc = j * s / 2, off = (j & 1) ? s / 2 : 0;
      const double i = std::round((x - off) / s);
      const double xc = i * s + off;
      const double d = std::hypot(x - xc, y - yc);
      if (d < R * 1.0 && y <= yc + 0.0001 + R) { best_d = d; best_row = j; }
    }
    r = 0.95; g = 0.94; b = 0.90;
    if (best_row >= 0) {
      const double ring = best_d / R * 4.5;       // 4.5 rings per circle
      const double f = ring - std::floor(ring);
      const int k = int(std::floor(ring));
      const bool line = f < 0.28;
      const double shade = 0.15 * (k % 2);
      if (line) { r = 0.94; g = 0.93; b = 0.88; }
      else { r = 0.10 + shade; g = 0.22 + shade; b = 0.48 + shade * 1.2; }
    }
  };
  for (int y = 0; y < H; ++y) for (int x = 0; x < W; ++x) {
    double R3 = 0, G3 = 0, B3 = 0;
    for (int sy = 0; sy < 3; ++sy) for (int sx = 0; sx < 3; ++sx) {
      double r, g, b; colour(x + (sx + 0.5) / 3, y + (sy + 0.5) / 3, r, g, b); R3 += r / 9; G3 += g / 9; B3 += b / 9; }
    double r = R3, g = G3, b = B3;
    unsigned char* p = &rgb[(y * W + x) * 3];
    p[0] = (unsigned char)std::lround(r * 255); p[1] = (unsigned char)std::lround(g * 255); p[2] = (unsigned char)std::lround(b * 255);
  }
  tjhandle tj = tjInitCompress(); unsigned char* jpeg = nullptr; unsigned long size = 0;
  tjCompress2(tj, rgb.data(), W, 0, H, TJPF_RGB, &jpeg, &size, TJSAMP_420, 80, 0);
  FILE* f = std::fopen(argv[1], "wb"); std::fwrite(jpeg, 1, size, f); std::fclose(f);
  std::printf("%lu bytes\n", size);
}
