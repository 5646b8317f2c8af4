#include "tests/support/files.h"

#include <fstream>
#include <iterator>

namespace citymorph::test {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace citymorph::test
