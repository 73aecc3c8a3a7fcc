// `litstream render`: one deterministic frame at animation time T, written as PNG or JPEG.
#include <boost/program_options.hpp>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "cli/commands.hpp"
#include "cli/read_options.hpp"
#include "encode/jpeg_encoder.hpp"
#include "encode/png_writer.hpp"
#include "params/param_json.hpp"
#include "params/param_table.hpp"
#include "render/renderer.hpp"
#include "render/texture_catalog.hpp"

namespace litstream::cli {

namespace po = boost::program_options;

namespace {

enum class Format { Png, Jpeg };

bool ends_with_ci(std::string s, const std::string& suffix) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot read the params file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int run_render(int argc, char** argv) {
  const auto data_dir = default_data_dir();
  po::options_description options("litstream render: write one frame as PNG or JPEG");
  options.add_options()("help,h", "show this help")(
      "out,o", po::value<std::string>(), "output file, *.png or *.jpg / *.jpeg (required)")(
      "params,p", po::value<std::string>(), "JSON file merged over the default parameters")(
      "time,t", po::value<double>()->default_value(0.0), "animation time in seconds")(
      "width,W", po::value<int>(), "frame width (overrides stream.width)")(
      "height,H", po::value<int>(), "frame height (overrides stream.height)")(
      "shaders", po::value<std::string>()->default_value((data_dir / "shaders").string()),
      "folder with the GLSL ES shaders")(
      "textures", po::value<std::string>()->default_value((data_dir / "textures").string()),
      "folder with *.jpg textures");
  po::variables_map vm;
  if (const auto parsed = read_options("render", options, vm, [&] {
        po::store(po::parse_command_line(argc, argv, options), vm);
      }))
    return *parsed;
  if (!vm.count("out")) {
    std::cerr << "litstream render: --out FILE.png|FILE.jpg is required\n" << options;
    return 2;
  }
  const std::string out = vm["out"].as<std::string>();
  Format format;
  if (ends_with_ci(out, ".png")) {
    format = Format::Png;
  } else if (ends_with_ci(out, ".jpg") || ends_with_ci(out, ".jpeg")) {
    format = Format::Jpeg;
  } else {
    std::cerr << "litstream render: " << out
              << ": unknown file type; the name must end in .png, .jpg or .jpeg\n";
    return 2;
  }
  const double t = vm["time"].as<double>();
  if (!std::isfinite(t)) {
    std::cerr << "litstream render: --time must be a finite number\n";
    return 2;
  }
  const std::string texture_dir = vm["textures"].as<std::string>();

  params::Params p;
  try {
    const params::ParamTable table(params::TableOptions{render::texture_names(texture_dir)});
    nlohmann::json patch = nlohmann::json::object();
    if (vm.count("params"))
      patch = params::parse_json_text(read_text(vm["params"].as<std::string>()));
    if (!patch.is_object()) throw params::ParamError("", "the params file is not a JSON object");
    // --width/--height go through the same validation as the file.
    if (vm.count("width")) patch["stream"]["width"] = vm["width"].as<int>();
    if (vm.count("height")) patch["stream"]["height"] = vm["height"].as<int>();
    p = params::apply_merge_patch(table, params::Params{}, patch);
  } catch (const params::ParamError& e) {
    std::cerr << "litstream render: bad parameters: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "litstream render: " << e.what() << "\n";
    return 2;
  }

  try {
    render::Renderer renderer(
        render::RendererOptions{vm["shaders"].as<std::string>(), texture_dir});
    render::RgbaFrame frame;
    renderer.render(p, t, frame);
    if (format == Format::Png) {
      encode::write_png(out, frame.pixels.data(), frame.width, frame.height, true);
    } else {
      encode::JpegEncoder encoder;
      std::vector<std::uint8_t> jpeg;
      encoder.encode(frame.pixels.data(), frame.width, frame.height, p.stream.quality, true, jpeg);
      std::ofstream file(out, std::ios::binary);
      file.write(reinterpret_cast<const char*>(jpeg.data()), std::streamsize(jpeg.size()));
      if (!file.flush()) throw std::runtime_error(out + ": write error");
    }
  } catch (const std::exception& e) {
    std::cerr << "litstream render: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace litstream::cli
