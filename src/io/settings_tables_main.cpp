// pathdeform_settings_tables: rewrites the generated parameter tables of docs/scenario.md and
// the README from the settings tables (io/settings_schema.hpp), or checks them (ctest
// settings_tables_current).
//
//   pathdeform_settings_tables [--check] docs/scenario.md README.md

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>

#include "pathdeform/io/files.hpp"
#include "pathdeform/io/settings_schema.hpp"

int main(int argc, char** argv) {
  bool check = false;
  int stale = 0, files = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--check") == 0) {
      check = true;
      continue;
    }
    ++files;
    try {
      std::ifstream in(argv[i], std::ios::binary);
      if (!in) throw std::runtime_error("cannot read the file");
      std::ostringstream text;
      text << in.rdbuf();
      const std::string current = pathdeform::io::updateSettingsTables(text.str());
      if (current == text.str()) continue;
      if (check) {
        std::fprintf(stderr,
                     "%s: the settings tables are stale; run pathdeform_settings_tables %s\n",
                     argv[i], argv[i]);
        ++stale;
      } else {
        pathdeform::io::writeFileAtomically(argv[i], current);
        std::printf("%s: settings tables rewritten\n", argv[i]);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", argv[i], e.what());
      return 2;
    }
  }
  if (files == 0) {
    std::fprintf(stderr, "usage: pathdeform_settings_tables [--check] FILE.md...\n");
    return 2;
  }
  return stale == 0 ? 0 : 1;
}
