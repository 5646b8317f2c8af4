#include "io/part_workers.h"

#include <TopExp_Explorer.hxx>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <type_traits>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/parallel.h"
#include "core/peak_memory.h"
#include "io/cad_shape.h"

namespace citymorph::io {

using validate::FlatFace;
using validate::SolidResult;
using validate::check_of;
using validate::check_solid;
using validate::solids_of;

namespace {

// The results of a part's process, as bytes through a pipe.
class Bytes {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    data_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_string(const std::string& text) {
    put<std::uint64_t>(text.size());
    data_ += text;
  }
  void put_point(const gp_Pnt& p) {
    for (double c : {p.X(), p.Y(), p.Z()}) put(c);
  }
  void put_ring(const Ring& ring) {
    put<std::uint64_t>(ring.size());
    for (const Point& p : ring) {
      put(CGAL::to_double(p.x()));
      put(CGAL::to_double(p.y()));
    }
  }
  std::string& data() { return data_; }

 private:
  std::string data_;
};

class BytesReader {
 public:
  explicit BytesReader(const std::string& data) : data_(data) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > data_.size()) throw std::runtime_error("a part's results end early");
    T value;
    std::memcpy(&value, data_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (at_ + n > data_.size()) throw std::runtime_error("a part's results end early");
    std::string text = data_.substr(at_, n);
    at_ += n;
    return text;
  }
  gp_Pnt get_point() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return gp_Pnt(x, y, z);
  }
  Ring get_ring() {
    const auto n = get<std::uint64_t>();
    std::vector<Point> points;
    for (std::uint64_t i = 0; i < n; ++i) {
      const double x = get<double>(), y = get<double>();
      points.emplace_back(x, y);
    }
    return Ring(points.begin(), points.end());
  }

 private:
  const std::string& data_;
  std::size_t at_ = 0;
};

void put_result(Bytes& out, const SolidResult& r) {
  out.put(r.check.volume);
  out.put<std::uint64_t>(r.check.findings.size());
  for (const Finding& f : r.check.findings) {
    out.put(static_cast<std::int32_t>(f.code));
    out.put<std::uint8_t>(f.measured.has_value());
    out.put(f.measured.value_or(0.0));
    out.put_string(f.message);
  }
  out.put<std::uint64_t>(r.faces.vertices.size());
  for (const gp_Pnt& p : r.faces.vertices) out.put_point(p);
  out.put<std::uint64_t>(r.faces.faces.size());
  for (const FlatFace& f : r.faces.faces) {
    out.put_point(f.origin);
    out.put_point(gp_Pnt(f.normal.XYZ()));
    out.put<std::int32_t>(f.u);
    out.put<std::int32_t>(f.v);
    out.put<std::uint8_t>(f.simple);
    out.put_ring(f.outer);
    out.put<std::uint64_t>(f.holes.size());
    for (const Ring& h : f.holes) out.put_ring(h);
    out.put<std::uint64_t>(f.corners.size());
    for (const gp_Pnt& p : f.corners) out.put_point(p);
  }
}

// The inverse of put_result; the findings as check_solid makes them, for the file at `path`.
SolidResult get_result(BytesReader& in, const std::string& path) {
  SolidResult r;
  r.check.volume = in.get<double>();
  for (auto n = in.get<std::uint64_t>(); n > 0; --n) {
    const auto code = static_cast<Code>(in.get<std::int32_t>());
    const bool measured = in.get<std::uint8_t>();
    const double value = in.get<double>();
    r.check.findings.push_back(Finding{code, code_info(code).severity, path, {}, {}, std::nullopt,
                                       measured ? std::optional<double>(value) : std::nullopt, std::nullopt,
                                       in.get_string()});
  }
  for (auto n = in.get<std::uint64_t>(); n > 0; --n) r.faces.vertices.push_back(in.get_point());
  for (auto n = in.get<std::uint64_t>(); n > 0; --n) {
    FlatFace& f = r.faces.faces.emplace_back();
    f.origin = in.get_point();
    f.normal = gp_Dir(in.get_point().XYZ());
    f.u = in.get<std::int32_t>();
    f.v = in.get<std::int32_t>();
    f.simple = in.get<std::uint8_t>();
    f.outer = in.get_ring();
    for (auto h = in.get<std::uint64_t>(); h > 0; --h) f.holes.push_back(in.get_ring());
    for (auto c = in.get<std::uint64_t>(); c > 0; --c) f.corners.push_back(in.get_point());
  }
  return r;
}

// In a part's process: reads part k, checks its solids and writes the results to fd; never returns. A part whose
// solids do not come back one for one (a shell left outside a solid, say) reports failure: the file is then read
// whole, which names what went wrong.
[[noreturn]] void run_part(const StepParts& parts, std::size_t k, const std::string& path, int fd) {
  const int quiet = ::open("/dev/null", O_WRONLY);  // OpenCASCADE's messages on stdout
  if (quiet >= 0) ::dup2(quiet, 1);
  Bytes out;
  try {
    const StepParts::Part& part = parts.parts[k];
    auto t = Clock::now();
    // The reader is left to the process's end: freeing its model costs a tenth of the reading (nyc-osm's raw STEP:
    // 0.74 of 7.9 s), and the process ends as soon as its results are written.
    std::unique_ptr<XSControl_Reader> reader = make_reader(false);
    std::istringstream in(step_part_text(parts, k));
    const TopoDS_Shape shape = transferred(*reader, reader->ReadStream(path.c_str(), in), path);
    reader.release();
    const double seconds_read = seconds_since(t);
    t = Clock::now();
    const std::vector<TopoDS_Solid> solids = solids_of(shape);
    const bool loose = TopExp_Explorer(shape, TopAbs_SHELL, TopAbs_SOLID).More();
    if (solids.size() != part.solids || loose) {
      out.put<std::uint8_t>(0);
    } else {
      out.put<std::uint8_t>(1);
      for (std::size_t i = 0; i < solids.size(); ++i)
        put_result(out, check_of(solids[i], path, part.first_solid + i + 1));
      out.put(seconds_read);
      out.put(seconds_since(t));
      out.put(peak_memory_mb());
    }
  } catch (...) {
    out.data().clear();
    out.put<std::uint8_t>(0);
  }
  const std::string& data = out.data();
  for (std::size_t at = 0; at < data.size();) {
    const ssize_t n = ::write(fd, data.data() + at, data.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(1);
    at += static_cast<std::size_t>(n);
  }
  ::_exit(0);
}

}  // namespace

// The parts read and checked by processes of their own, `threads` at once (OpenCASCADE's readers share state
// between threads); std::nullopt when a part failed.
std::optional<ReadResult> read_in_parts(const std::string& path, const StepParts& parts, unsigned threads) {
  make_reader(false);  // the no-healing resource file exists before any process forks
  struct Running {
    pid_t pid;
    int fd;
    std::size_t part;
    std::string data;
  };
  const std::size_t n = parts.parts.size();
  const unsigned at_once = static_cast<unsigned>(std::min<std::size_t>(thread_count(threads), n));
  std::vector<std::string> results(n);
  std::vector<Running> running;
  std::size_t next = 0;
  bool failed = false;
  std::fflush(nullptr);
  while ((next < n && !failed) || !running.empty()) {
    while (!failed && next < n && running.size() < at_once) {
      int fds[2];
      if (::pipe(fds) != 0) {
        failed = true;
        break;
      }
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(fds[0]);
        run_part(parts, next, path, fds[1]);
      }
      ::close(fds[1]);
      if (pid < 0) {
        ::close(fds[0]);
        failed = true;
        break;
      }
      running.push_back(Running{pid, fds[0], next++, {}});
    }
    if (running.empty()) break;
    std::vector<pollfd> polls;
    for (const Running& r : running) polls.push_back(pollfd{r.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), -1) < 0 && errno != EINTR) failed = true;
    for (std::size_t i = running.size(); i-- > 0;) {
      if (!(polls[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Running& r = running[i];
      char buffer[1 << 16];
      const ssize_t got = ::read(r.fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got > 0) {
        r.data.append(buffer, static_cast<std::size_t>(got));
        continue;
      }
      ::close(r.fd);
      int status = 0;
      while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (got < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) failed = true;
      results[r.part] = std::move(r.data);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  if (failed) return std::nullopt;
  ReadResult out;
  out.parts = n;
  out.parts_at_once = at_once;
  for (std::size_t k = 0; k < n; ++k) {
    BytesReader in(results[k]);
    if (in.get<std::uint8_t>() != 1) return std::nullopt;
    for (std::size_t i = 0; i < parts.parts[k].solids; ++i) out.solids.push_back(get_result(in, path));
    out.seconds_read += in.get<double>();
    out.seconds_solids += in.get<double>();
    out.part_peak_mb = std::max(out.part_peak_mb, in.get<double>());
    results[k].clear();
    results[k].shrink_to_fit();
  }
  return out;
}

}  // namespace citymorph::io
