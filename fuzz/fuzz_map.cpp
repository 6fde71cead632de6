// Fuzz target: arbitrary bytes as a map_server YAML and its image. The input is the YAML
// text, a line "%%IMAGE%%", then the image bytes (written to image.pgm beside the YAML).
// io::loadMap may only throw maps::MapError; a map it accepts must be consistent.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "pathdeform/io/map_file.hpp"
#include "pathdeform/maps/occupancy_map.hpp"

namespace {

namespace fs = std::filesystem;

[[noreturn]] void bug(const char* what, const char* detail) {
  std::fprintf(stderr, "fuzz_map: %s: %s\n", what, detail);
  std::abort();
}

const fs::path& scratch() {
  static const fs::path dir = [] {
    // One directory per process: fuzz/run.sh may run several jobs at once.
    const fs::path d = fs::temp_directory_path() /
                       ("pathdeform-fuzz-map-" + std::to_string(static_cast<long>(getpid())));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const fs::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) bug("cannot write scratch file", file.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "%%IMAGE%%\n";
  const std::size_t cut = input.find(kSeparator);
  const std::string_view yaml = input.substr(0, cut);
  const std::string_view image =
      cut == std::string_view::npos ? std::string_view() : input.substr(cut + kSeparator.size());
  const fs::path yaml_file = scratch() / "map.yaml";
  write(yaml_file, yaml);
  write(scratch() / "image.pgm", image);

  pathdeform::maps::OccupancyMap map;
  try {
    map = pathdeform::io::loadMap(yaml_file.string());
  } catch (const pathdeform::maps::MapError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos)
      bug("error message is not one line", message.c_str());
    return 0;
  } catch (const std::exception& e) {
    bug("loadMap threw something other than MapError", e.what());
  } catch (...) {
    bug("loadMap threw a non-std exception", "");
  }
  if (map.width() <= 0 || map.height() <= 0) bug("accepted an empty map", "");
  if (!(map.resolution() > 0.0)) bug("accepted a non-positive resolution", "");
  const auto points = map.boundaryPoints(true);
  for (const auto& p : points) {
    if (!p.allFinite()) bug("non-finite boundary point", "");
    int col = 0, row = 0;
    (void)map.cellOf(p, col, row);
  }
  if (!map.bounds().allFinite()) bug("non-finite bounds", "");
  return 0;
}
