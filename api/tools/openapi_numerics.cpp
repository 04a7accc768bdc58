// Writes the numerics schema of api/openapi.yaml from the table (api/src/numerics_table.cpp), or
// checks that the file holds it:
//   slosh_openapi_numerics FILE           rewrite the generated block of FILE
//   slosh_openapi_numerics --check FILE   exit 1 when the block differs from the table
// The build runs the first as `cmake --build build --target openapi_numerics`; ctest runs the
// second (slosh_openapi_numerics_current).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "slosh/api/numerics_table.hpp"

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::string(argv[1]) == "--check";
  if (argc != 2 && !check) {
    std::cerr << "usage: slosh_openapi_numerics [--check] FILE\n";
    return 2;
  }
  const std::string path = argv[argc - 1];
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "slosh_openapi_numerics: cannot read " << path << "\n";
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  std::string updated;
  try {
    updated = slosh::api::with_numerics_schema(text.str());
  } catch (const std::exception& e) {
    std::cerr << "slosh_openapi_numerics: " << path << ": " << e.what() << "\n";
    return 2;
  }
  if (check) {
    if (updated == text.str()) return 0;
    std::cerr << "slosh_openapi_numerics: the numerics schema in " << path
              << " differs from the table in api/src/numerics_table.cpp; rewrite it with\n"
              << "  cmake --build build --target openapi_numerics\n";
    return 1;
  }
  if (updated == text.str()) return 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << updated;
  if (!out) {
    std::cerr << "slosh_openapi_numerics: cannot write " << path << "\n";
    return 2;
  }
  std::cout << "slosh_openapi_numerics: wrote the numerics schema of " << path << "\n";
  return 0;
}
