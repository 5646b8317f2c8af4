#include "io/cad_format.h"

#include <algorithm>
#include <charconv>

namespace citymorph::io {

// Appends the shortest text that reads back as the same double, in the form STEP and IGES want ("1.",
// "2.5E-07").
void append_real(std::string& out, double v) {
  if (v == 0) {
    out += "0.";
    return;
  }
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  char* e = std::find(buf, end, 'e');
  const bool has_dot = std::find(buf, e, '.') != e;
  out.append(buf, e);
  if (!has_dot) out += '.';
  if (e != end) {
    out += 'E';
    out.append(e + 1, end);
  }
}

std::string real(double v) {
  std::string s;
  append_real(s, v);
  return s;
}

}  // namespace citymorph::io
