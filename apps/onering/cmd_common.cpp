#include "cmd_common.hpp"

#include "onering/core/error.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#ifndef ONERING_SCRIPTS_DIR  // the source tree's scripts/, set by apps/CMakeLists.txt
#define ONERING_SCRIPTS_DIR ""
#endif

namespace onering::cli {

io::ReadResult read_input(const std::filesystem::path& file, bool drop_invalid, bool quiet) {
  io::ReadOptions ro;
  ro.drop_invalid = drop_invalid;
  io::ReadResult r = io::read_points(file, ro);
  if (r.dropped_invalid > 0 && !quiet)
    std::fprintf(stderr, "onering: %s: dropped %zu points with NaN or infinite coordinates\n", file.string().c_str(),
                 r.dropped_invalid);
  return r;
}

std::string rate_text(double pps) {
  char buf[64];
  if (pps >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2f M", pps / 1e6);
  else if (pps >= 1e3)
    std::snprintf(buf, sizeof buf, "%.1f k", pps / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.0f", pps);
  return buf;
}

std::filesystem::path find_script(const char* name) {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("ONERING_SCRIPTS_DIR")) dirs.emplace_back(env);
  if (*ONERING_SCRIPTS_DIR) dirs.emplace_back(ONERING_SCRIPTS_DIR);
  dirs.emplace_back("scripts");
  for (const auto& d : dirs) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(d / name, ec)) return d / name;
  }
  return std::filesystem::path("scripts") / name;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

}  // namespace onering::cli
