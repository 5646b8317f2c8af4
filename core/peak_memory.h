// Peak resident memory of this process since it started (VmHWM, Linux), in MB; 0 when unknown.
#pragma once

#include <fstream>
#include <string>

namespace citymorph {

inline double peak_memory_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kb = 0;
  while (status >> key)
    if (key == "VmHWM:" && status >> kb) return kb / 1024;
  return 0;
}

}  // namespace citymorph
