// Writes the embedded sample district (a deterministic, degenerate test city) as a shapefile.
#include <cstdio>
#include <exception>

#include "io/sample_district.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: citymorph-sample OUT.shp\n");
    return 2;
  }
  try {
    citymorph::io::write_sample_district(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "citymorph-sample: %s\n", e.what());
    return 4;
  }
  return 0;
}
