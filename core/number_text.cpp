#include "core/number_text.h"

#include <sstream>

namespace citymorph {

std::string number_text(double v, int significant) {
  std::ostringstream os;
  os.precision(significant);
  os << v;
  return os.str();
}

std::string metres_text(double v, int significant) {
  std::string text = number_text(v, significant);
  text += " m";
  return text;
}

}  // namespace citymorph
