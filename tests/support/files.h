// Files the tests read back whole.
#pragma once

#include <filesystem>
#include <string>

namespace citymorph::test {

// The file's bytes ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);

}  // namespace citymorph::test
