// Numbers as the messages, the help and the report print them: the shortest form with at most `significant`
// significant digits (the stream's general format, so 2.5 and 1e+06, never trailing zeros).
#pragma once

#include <string>

namespace citymorph {

std::string number_text(double v, int significant = 6);

// "<v> m", for lengths in a message.
std::string metres_text(double v, int significant = 6);

}  // namespace citymorph
