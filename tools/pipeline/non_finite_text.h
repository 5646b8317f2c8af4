// The write stage's last guard on a text output: where it spells a number that is not finite.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace citymorph {

// Where a text file spells a number `inf`, `infinity` or `nan` (a whole word, any case, signed or not: a word is a
// run of letters, digits and '_'), as "line N: TEXT" (the line's first 120 characters); nullopt when nowhere. The
// file is read once in blocks (a city's STEP or IGES runs to hundreds of megabytes); only a hit reads it again, to
// the line that holds it.
std::optional<std::string> non_finite_word(const std::filesystem::path& file);

}  // namespace citymorph
