#include "io/osm_tags.h"

#include <cctype>
#include <cmath>
#include <string>

#include "core/params.h"

namespace citymorph::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// A quoted hstore token starting at text[i] == '"'; i ends after the closing quote.
std::optional<std::string> quoted(std::string_view text, std::size_t& i) {
  if (i >= text.size() || text[i] != '"') return std::nullopt;
  std::string out;
  for (++i; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size()) {
      out += text[++i];
    } else if (text[i] == '"') {
      ++i;
      return out;
    } else {
      out += text[i];
    }
  }
  return std::nullopt;
}

// A plain decimal number, with a decimal comma allowed ("12,5"); no sign, no exponent, no thousands separator.
std::optional<double> decimal(std::string_view s) {
  std::string t(trim(s));
  if (t.empty()) return std::nullopt;
  std::size_t separators = 0;
  for (char& c : t) {
    if (c == ',') c = '.';
    if (c == '.') ++separators;
    else if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
  }
  if (separators > 1 || t == ".") return std::nullopt;
  return parse_number(t);
}

}  // namespace

std::optional<std::map<std::string, std::string>> parse_hstore(std::string_view text) {
  std::map<std::string, std::string> tags;
  std::size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  skip_space();
  while (i < text.size()) {
    std::optional<std::string> key = quoted(text, i);
    if (!key) return std::nullopt;
    skip_space();
    if (text.substr(i, 2) != "=>") return std::nullopt;
    i += 2;
    skip_space();
    std::optional<std::string> value = quoted(text, i);
    if (!value) return std::nullopt;
    tags[*key] = *value;
    skip_space();
    if (i < text.size()) {
      if (text[i] != ',') return std::nullopt;
      ++i;
      skip_space();
    }
  }
  return tags;
}

std::optional<double> parse_osm_length(std::string_view text) {
  const std::string_view t = trim(text);
  std::optional<double> metres;
  // Feet and inches: 12'6" or 12' or 6".
  if (const std::size_t foot = t.find('\''); foot != std::string_view::npos) {
    const auto feet = decimal(t.substr(0, foot));
    std::string_view rest = trim(t.substr(foot + 1));
    double inches = 0;
    if (!rest.empty()) {
      if (rest.back() != '"') return std::nullopt;
      const auto in = decimal(rest.substr(0, rest.size() - 1));
      if (!in) return std::nullopt;
      inches = *in;
    }
    if (!feet) return std::nullopt;
    metres = *feet * 0.3048 + inches * 0.0254;
  } else {
    // A number and an optional unit word.
    std::size_t end = 0;
    while (end < t.size() && (std::isdigit(static_cast<unsigned char>(t[end])) || t[end] == '.' || t[end] == ','))
      ++end;
    const auto number = decimal(t.substr(0, end));
    if (!number) return std::nullopt;
    const std::string_view unit = trim(t.substr(end));
    if (unit.empty() || unit == "m" || unit == "metre" || unit == "metres" || unit == "meter" || unit == "meters")
      metres = *number;
    else if (unit == "ft" || unit == "feet" || unit == "foot")
      metres = *number * 0.3048;
    else if (unit == "\"" || unit == "in")
      metres = *number * 0.0254;
    else
      return std::nullopt;
  }
  if (!metres || !std::isfinite(*metres) || *metres <= 0) return std::nullopt;
  return metres;
}

std::optional<double> parse_osm_levels(std::string_view text) {
  const auto v = decimal(text);
  if (!v || !std::isfinite(*v) || *v < 0) return std::nullopt;
  return v;
}

}  // namespace citymorph::io
