#include "io/cad_reader.h"

#include "io/cad_shape.h"
#include "io/cad_writers.h"
#include "io/step_parts.h"

#include "core/box_pairs.h"
#include "core/parallel.h"
#include "core/peak_memory.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom_Plane.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace citymorph::io {

bool is_cad_input(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
}

namespace {

// OpenCASCADE's STEP reader heals what it translates (ShapeFix reorients faces, closes wires, moves vertices onto
// edges), which would hide the very defects a check is for, and takes most of the reading time (nyc-osm's raw STEP:
// 5.8 of its 6.6 s of translation). Healing is skipped by naming a sequence of no operators, and OpenCASCADE takes
// sequences only from a resource file: written once per process to a temporary folder, removed at exit.
class NoHealingResource {
 public:
  static constexpr const char* kName = "CitymorphStepRead";
  static constexpr const char* kSequence = "CitymorphNoHealing";
  NoHealingResource() {
    dir_ = std::filesystem::temp_directory_path() / ("citymorph-occt-" + std::to_string(::getpid()));
    std::error_code failed;
    std::filesystem::create_directories(dir_, failed);
    std::ofstream(dir_ / kName) << kSequence << ".exec.op :\n";
    ::setenv((std::string("CSF_") + kName + "Defaults").c_str(), dir_.c_str(), 1);
  }
  ~NoHealingResource() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

 private:
  std::filesystem::path dir_;
};

// A reader set up the one way the project reads CAD files.
std::unique_ptr<XSControl_Reader> make_reader(bool iges) {
  std::unique_ptr<XSControl_Reader> reader;
  if (iges)
    reader = std::make_unique<IGESControl_Reader>();
  else
    reader = std::make_unique<STEPControl_Reader>();
  // OpenCASCADE converts lengths to its session unit; in metres, volumes read back equal area x height only
  // if the file really declares metres. Set after the reader: its controller resets the statics.
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  if (!iges) {
    static const NoHealingResource no_healing;
    Interface_Static::SetCVal("read.step.resource.name", NoHealingResource::kName);
    Interface_Static::SetCVal("read.step.sequence", NoHealingResource::kSequence);
  }
  return reader;
}

TopoDS_Shape transferred(XSControl_Reader& reader, IFSelect_ReturnStatus read, const std::string& path) {
  if (read != IFSelect_RetDone) throw std::runtime_error(path + ": OpenCASCADE cannot read it");
  reader.TransferRoots();
  return reader.OneShape();
}

}  // namespace

TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string ext = lower_extension(path);
  const std::unique_ptr<XSControl_Reader> reader = make_reader(ext == ".igs" || ext == ".iges");
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  return transferred(*reader, reader->ReadFile(path.c_str()), path);
}

namespace {

constexpr double kGap = 1e-3;    // metres: a solid's vertices and edges meet what they bound within this
constexpr double kOnFace = 1e-6;  // metres: a vertex this close to a face's plane, or to a corner, is on it

// A planar face of a solid read back: its plane with the outward normal, its rings projected along the axis
// nearest the normal (rings of fewer than three vertices left out), and its corners.
struct FlatFace {
  gp_Pnt origin;
  gp_Dir normal;
  int u = 0, v = 1;
  Ring outer;
  std::vector<Ring> holes;
  bool simple = false;  // every ring simple, the outer one there
  std::vector<gp_Pnt> corners;
};

struct SolidFaces {
  std::vector<gp_Pnt> vertices;
  std::vector<FlatFace> faces;
};

SolidFaces faces_of(const TopoDS_Solid& solid) {
  SolidFaces out;
  TopTools_IndexedMapOfShape vertices;  // each vertex once (an explorer visits it once per edge)
  TopExp::MapShapes(solid, TopAbs_VERTEX, vertices);
  for (int i = 1; i <= vertices.Extent(); ++i) out.vertices.push_back(BRep_Tool::Pnt(TopoDS::Vertex(vertices(i))));
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    const Handle(Geom_Plane) plane = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(face));
    if (plane.IsNull()) continue;
    FlatFace f;
    f.origin = plane->Location();
    f.normal = plane->Axis().Direction();
    if (face.Orientation() == TopAbs_REVERSED) f.normal.Reverse();
    const std::array<double, 3> n{std::abs(f.normal.X()), std::abs(f.normal.Y()), std::abs(f.normal.Z())};
    const int drop = n[2] >= n[0] && n[2] >= n[1] ? 2 : n[0] >= n[1] ? 0 : 1;
    f.u = drop == 0 ? 1 : 0;
    f.v = drop == 2 ? 1 : 2;
    const TopoDS_Wire outer = BRepTools::OuterWire(face);
    f.simple = true;
    bool has_outer = false;
    for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
      std::vector<Point> ring;
      for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), face); e.More(); e.Next()) {
        const gp_Pnt p = BRep_Tool::Pnt(e.CurrentVertex());
        ring.push_back(Point(p.Coord(f.u + 1), p.Coord(f.v + 1)));
        f.corners.push_back(p);
      }
      if (ring.size() < 3) continue;
      f.simple = f.simple && CGAL::is_simple_2(ring.begin(), ring.end(), Kernel());
      const bool is_outer = w.Current().IsSame(outer);
      has_outer = has_outer || is_outer;
      (is_outer ? f.outer : f.holes.emplace_back()) = Ring(ring.begin(), ring.end());
    }
    f.simple = f.simple && has_outer;
    out.faces.push_back(std::move(f));
  }
  return out;
}

// The lowest face of the solid whose outward normal points down, as a footprint (outer counter-clockwise).
std::optional<Building> floor_of(const SolidFaces& solid, int number) {
  const FlatFace* lowest = nullptr;
  for (const FlatFace& f : solid.faces)
    if (f.normal.Z() < -0.999 && (!lowest || f.origin.Z() < lowest->origin.Z())) lowest = &f;
  if (!lowest) return std::nullopt;
  auto oriented = [](Ring ring, bool outer) {  // a ring that is not simple stays as it is, for the validator
    if (ring.size() >= 3 && ring.is_simple() && (ring.orientation() == CGAL::CLOCKWISE) == outer)
      ring.reverse_orientation();
    return ring;
  };
  std::vector<Ring> holes;
  for (const Ring& h : lowest->holes) holes.push_back(oriented(h, false));
  const double base = lowest->origin.Z();
  double top = base;
  for (const gp_Pnt& p : solid.vertices) top = std::max(top, p.Z());
  Building b;
  b.id = number;
  b.footprint = Footprint(oriented(lowest->outer, true), holes.begin(), holes.end());
  b.base = base;
  b.height = top - base;
  return b;
}

// Whether p lies in face f, inside it or on its edges, without being one of its corners.
bool inside_face(const FlatFace& f, const gp_Pnt& p) {
  if (!f.simple || std::abs(gp_Vec(f.origin, p).Dot(gp_Vec(f.normal))) > kOnFace) return false;
  for (const gp_Pnt& c : f.corners)
    if (c.Distance(p) <= kOnFace) return false;
  const Point q(p.Coord(f.u + 1), p.Coord(f.v + 1));
  if (f.outer.bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) return false;
  for (const Ring& h : f.holes)
    if (h.bounded_side(q) == CGAL::ON_BOUNDED_SIDE) return false;
  return true;
}

// The vertices of `a` that lie in a face of `b` without being a corner of it: there the two solids do not meet
// face to face (a wall of one ends in the middle of the other's wall).
std::vector<gp_Pnt> vertices_inside_faces(const SolidFaces& a, const SolidFaces& b) {
  std::vector<gp_Pnt> out;
  for (const gp_Pnt& p : a.vertices)
    if (std::any_of(b.faces.begin(), b.faces.end(), [&](const FlatFace& f) { return inside_face(f, p); }))
      out.push_back(p);
  return out;
}

}  // namespace

SolidCheck check_solid(const TopoDS_Solid& solid, const std::string& path, std::size_t number) {
  SolidCheck check;
  auto add = [&](Code code, std::optional<double> measured, const std::string& what) {
    check.findings.push_back(Finding{code, code_info(code).severity, path, {}, {}, std::nullopt, measured,
                                     std::nullopt, "solid " + std::to_string(number) + ": " + what});
  };
  if (!BRepCheck_Analyzer(solid).IsValid()) add(Code::solid_invalid, std::nullopt, "BRepCheck_Analyzer rejects it");
  for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next())
    if (!BRep_Tool::IsClosed(sh.Current())) add(Code::solid_not_closed, std::nullopt, "a shell is open");
  TopTools_IndexedDataMapOfShapeListOfShape faces_of_edge;
  TopExp::MapShapesAndAncestors(solid, TopAbs_EDGE, TopAbs_FACE, faces_of_edge);
  std::size_t bad_edges = 0;
  for (int i = 1; i <= faces_of_edge.Extent(); ++i)
    if (!BRep_Tool::Degenerated(TopoDS::Edge(faces_of_edge.FindKey(i))) && faces_of_edge(i).Extent() != 2)
      ++bad_edges;
  if (bad_edges)
    add(Code::solid_non_manifold_edge, static_cast<double>(bad_edges),
        std::to_string(bad_edges) + " edges not shared by exactly two faces");
  // The reader gives a vertex or edge the tolerance it needs to meet what it bounds: a wide one is a gap in the file.
  double widest = 0;
  for (TopExp_Explorer v(solid, TopAbs_VERTEX); v.More(); v.Next())
    widest = std::max(widest, BRep_Tool::Tolerance(TopoDS::Vertex(v.Current())));
  for (TopExp_Explorer e(solid, TopAbs_EDGE); e.More(); e.Next())
    widest = std::max(widest, BRep_Tool::Tolerance(TopoDS::Edge(e.Current())));
  if (widest > kGap)
    add(Code::solid_gap, widest,
        "a vertex or edge needs a tolerance of " + std::to_string(widest) + " m to meet its edges and faces");
  GProp_GProps props;
  BRepGProp::VolumeProperties(solid, props);
  check.volume = props.Mass();
  if (props.Mass() < 0) add(Code::solid_inside_out, props.Mass(), "negative volume: faces point inwards");
  return check;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What the check of one solid leaves for the file's check: its own findings and volume, its faces for the contacts.
struct SolidResult {
  SolidCheck check;
  SolidFaces faces;
};

struct ReadResult {
  std::vector<SolidResult> solids;          // in the file's order
  std::vector<bool> loose_shells_closed;    // shells outside any solid
  std::size_t parts = 0;                    // 0: the file read whole in this process
  double seconds_split = 0, seconds_read = 0, seconds_solids = 0, part_peak_mb = 0;
  unsigned parts_at_once = 0;
};

std::vector<TopoDS_Solid> solids_of(const TopoDS_Shape& shape) {
  std::vector<TopoDS_Solid> solids;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) solids.push_back(TopoDS::Solid(ex.Current()));
  return solids;
}

SolidResult check_of(const TopoDS_Solid& solid, const std::string& path, std::size_t number) {
  return SolidResult{check_solid(solid, path, number), faces_of(solid)};
}

// The file read whole by OpenCASCADE in this process, its solids checked `threads` at once.
ReadResult read_whole(const std::string& path, unsigned threads) {
  ReadResult out;
  auto t = Clock::now();
  const TopoDS_Shape shape = read_cad_shape(path);
  out.seconds_read = seconds_since(t);
  t = Clock::now();
  const std::vector<TopoDS_Solid> solids = solids_of(shape);
  out.solids.resize(solids.size());
  parallel_for(solids.size(), threads, [&](std::size_t i) { out.solids[i] = check_of(solids[i], path, i + 1); });
  for (TopExp_Explorer ex(shape, TopAbs_SHELL, TopAbs_SOLID); ex.More(); ex.Next())
    out.loose_shells_closed.push_back(BRep_Tool::IsClosed(ex.Current()));
  out.seconds_solids = seconds_since(t);
  return out;
}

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

}  // namespace

CadCheck check_cad_file(const std::string& path, unsigned threads, std::uint64_t part_bytes) {
  const std::string ext = lower_extension(path);
  std::optional<ReadResult> read;  // a missing file is not cut (split_step) and read_whole names it
  if (part_bytes > 0 && (ext == ".step" || ext == ".stp")) {
    const auto t = Clock::now();
    const std::optional<StepParts> parts = split_step(path, part_bytes);
    const double seconds_split = seconds_since(t);
    if (parts) read = read_in_parts(path, *parts, threads);
    if (read) read->seconds_split = seconds_split;
  }
  if (!read) read = read_whole(path, threads);
  CadCheck check;
  check.parts = read->parts;
  check.seconds_split = read->seconds_split;
  check.seconds_read = read->seconds_read;
  check.part_peak_mb = read->part_peak_mb;
  check.parts_at_once = read->parts_at_once;
  auto add = [&](Code code, std::size_t solid, std::optional<double> measured, const std::string& what) {
    Finding f{code, code_info(code).severity, path, {}, {}, std::nullopt, measured, std::nullopt,
              "solid " + std::to_string(solid) + ": " + what};
    check.findings.push_back(std::move(f));
  };
  // The results gathered in the file's order.
  auto t = Clock::now();
  std::vector<SolidFaces> faces;  // of the solids with a floor, in the order of check.floors
  for (SolidResult& one : read->solids) {
    ++check.solids;
    check.volume += one.check.volume;
    for (Finding& f : one.check.findings) check.findings.push_back(std::move(f));
    if (std::optional<Building> floor = floor_of(one.faces, static_cast<int>(check.solids))) {
      check.floors.push_back(std::move(*floor));
      faces.push_back(std::move(one.faces));
    }
  }
  read->solids.clear();
  check.seconds_solids = read->seconds_solids + seconds_since(t);
  t = Clock::now();
  // Between touching solids (their floors' boxes meet): every vertex of one on the other's faces is a corner there.
  for (auto [i, j] : box_pairs(check.floors, kOnFace)) {
    for (auto [from, to] : {std::pair{i, j}, std::pair{j, i}}) {
      const std::vector<gp_Pnt> bad = vertices_inside_faces(faces[from], faces[to]);
      if (bad.empty()) continue;
      const int a = check.floors[from].id, b = check.floors[to].id;
      Finding f{Code::solid_non_conforming, code_info(Code::solid_non_conforming).severity, path, {}, {a, b},
                Point(bad[0].X(), bad[0].Y()), static_cast<double>(bad.size()), kOnFace,
                "solids " + std::to_string(a) + " and " + std::to_string(b) + ": " + std::to_string(bad.size()) +
                    " vertices of solid " + std::to_string(a) + " lie in a face of solid " + std::to_string(b) +
                    " that has no corner there (first at z " + std::to_string(bad[0].Z()) +
                    "); the solids do not meet face to face"};
      check.findings.push_back(std::move(f));
    }
  }
  check.seconds_contacts = seconds_since(t);
  // A solid whose shell does not close may come back as a bare shell: count it as a solid that is open.
  for (const bool closed : read->loose_shells_closed)
    add(Code::solid_not_closed, ++check.solids, std::nullopt,
        closed ? "a shell outside any solid" : "an open shell, read back as no solid");
  if (check.solids == 0) {
    Finding f{Code::input_unreadable, code_info(Code::input_unreadable).severity, path, {}, {}, std::nullopt,
              std::nullopt, std::nullopt, path + ": no solid in the file"};
    check.findings.push_back(std::move(f));
  }
  return check;
}

}  // namespace citymorph::io
