#include "tools/pipeline/non_finite_text.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <vector>

namespace citymorph {
namespace {

// What each byte is to the scan: not part of a word, part of one, or the first letter of a word that may be a
// non-finite number (i, n in any case).
enum Kind : std::uint8_t { apart = 0, word = 1, may_start = 2 };

constexpr std::array<std::uint8_t, 256> make_kinds() {
  std::array<std::uint8_t, 256> kinds{};
  for (int c = 0; c < 256; ++c) {
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    if (letter || (c >= '0' && c <= '9') || c == '_') kinds[c] = word;
  }
  for (char c : {'i', 'I', 'n', 'N'}) kinds[static_cast<unsigned char>(c)] = may_start;
  return kinds;
}
constexpr std::array<std::uint8_t, 256> kKinds = make_kinds();

// Whether the whole word w[0, n) is inf, infinity or nan, in any case.
bool is_non_finite(const char* w, std::size_t n) {
  auto is = [&](const char* name) {
    for (std::size_t i = 0; i < n; ++i)
      if ((w[i] | 0x20) != name[i]) return false;
    return name[n] == '\0';
  };
  return (n == 3 && (is("inf") || is("nan"))) || (n == 8 && is("infinity"));
}

// The byte offset of the first non-finite word of `in`, if any.
std::optional<std::uint64_t> first_hit(std::istream& in) {
  constexpr std::size_t kBlock = 1 << 20, kLongest = 8;  // "infinity"
  std::vector<char> buf(kBlock + kLongest + 1);
  std::size_t kept = 0;      // bytes carried over from the last block: a word that may run on
  std::uint64_t start = 0;   // the offset of buf[0] in the file
  bool after_word = false;   // whether the byte before buf[0] belongs to a word
  while (true) {
    in.read(buf.data() + kept, static_cast<std::streamsize>(kBlock));
    const std::size_t size = kept + static_cast<std::size_t>(in.gcount());
    const bool last = size < kept + kBlock;
    // A word starting at i is judged once the byte after its ninth is in the buffer (or the file ends).
    const std::size_t judged = last ? size : size - kLongest - 1;
    std::size_t i = 0;
    while (true) {
      while (i < judged && kKinds[static_cast<unsigned char>(buf[i])] != may_start) ++i;
      if (i == judged) break;
      const bool starts = i ? kKinds[static_cast<unsigned char>(buf[i - 1])] == apart : !after_word;
      if (starts) {
        std::size_t n = 1;
        while (i + n < size && n <= kLongest && kKinds[static_cast<unsigned char>(buf[i + n])] != apart) ++n;
        if (is_non_finite(buf.data() + i, n)) return start + i;
      }
      ++i;
    }
    if (last) return std::nullopt;
    after_word = i ? kKinds[static_cast<unsigned char>(buf[i - 1])] != apart : after_word;
    std::copy(buf.begin() + static_cast<std::ptrdiff_t>(i), buf.begin() + static_cast<std::ptrdiff_t>(size),
              buf.begin());
    kept = size - i;
    start += i;
  }
}

}  // namespace

std::optional<std::string> non_finite_word(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::optional<std::uint64_t> hit = first_hit(in);
  if (!hit) return std::nullopt;
  std::ifstream again(file, std::ios::binary);
  std::string line;
  std::uint64_t at = 0;
  for (std::size_t n = 1; std::getline(again, line); ++n) {
    at += line.size() + 1;
    if (at > *hit) return "line " + std::to_string(n) + ": " + line.substr(0, 120);
  }
  return "line ?: " + line.substr(0, 120);  // not reached: the hit lies on some line
}

}  // namespace citymorph
