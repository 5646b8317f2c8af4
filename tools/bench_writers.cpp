// Writer speed: N octagonal prisms to IGES and STEP, for N = 2,500 ... 20,000; prints time per size and the
// fitted exponent of time against N (1 means linear). Each time is the fastest of three runs (this kind of machine
// is shared: single runs vary by up to 1.5x). Usage: citymorph-bench-writers [OUT_DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/cad_writers.h"

using namespace citymorph;

namespace {

CityModel prisms(int n) {
  CityModel m;
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    Ring r;
    const double cx = (i % side) * 30.0, cy = (i / side) * 30.0;
    for (int k = 0; k < 8; ++k) r.push_back(Point(cx + 10 * std::cos(k * M_PI / 4), cy + 10 * std::sin(k * M_PI / 4)));
    m.buildings.push_back(Building{i + 1, {}, Footprint(r), 10.0 + i % 40});
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : std::filesystem::temp_directory_path();
  std::printf("%8s %10s %10s %12s %12s\n", "solids", "iges s", "step s", "iges MB", "step MB");
  std::vector<double> ns, ti, ts;
  for (int n : {2500, 5000, 10000, 20000}) {
    const CityModel m = prisms(n);
    double t[2];
    std::uintmax_t size[2];
    const char* names[2] = {"bench.igs", "bench.step"};
    for (int k = 0; k < 2; ++k) {
      const auto path = (dir / names[k]).string();
      t[k] = 1e300;
      for (int run = 0; run < 3; ++run) {
        const auto start = std::chrono::steady_clock::now();
        io::write_cad(m, path);
        t[k] = std::min(t[k], std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      size[k] = std::filesystem::file_size(path);
      std::filesystem::remove(path);
    }
    std::printf("%8d %10.3f %10.3f %12.1f %12.1f\n", n, t[0], t[1], size[0] / 1e6, size[1] / 1e6);
    ns.push_back(std::log(n)), ti.push_back(std::log(t[0])), ts.push_back(std::log(t[1]));
  }
  auto slope = [&](const std::vector<double>& y) {
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < ns.size(); ++i) mx += ns[i] / ns.size(), my += y[i] / ns.size();
    for (std::size_t i = 0; i < ns.size(); ++i) sxy += (ns[i] - mx) * (y[i] - my), sxx += (ns[i] - mx) * (ns[i] - mx);
    return sxy / sxx;
  };
  std::printf("fitted exponent: iges %.2f, step %.2f\n", slope(ti), slope(ts));
  return 0;
}
