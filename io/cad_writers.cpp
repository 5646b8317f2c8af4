#include "io/cad_writers.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

#include "core/extrude.h"

namespace citymorph::io {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The shortest text that reads back as the same double, in the form STEP and IGES want ("1.", "2.5E-07").
std::string real(double v) {
  if (v == 0) return "0.";
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  const auto e = s.find('e');
  std::string mantissa = s.substr(0, e), exponent = e == std::string::npos ? "" : s.substr(e + 1);
  if (mantissa.find('.') == std::string::npos) mantissa += '.';
  return exponent.empty() ? mantissa : mantissa + "E" + exponent;
}

class Output {
 public:
  explicit Output(const std::string& path) : path_(path), out_(path, std::ios::binary) {
    if (!out_) throw std::runtime_error(path + ": cannot write");
    out_.rdbuf()->pubsetbuf(buffer_.data(), buffer_.size());
  }
  std::ofstream& stream() { return out_; }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": writing failed");
  }

 private:
  std::string path_;
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  std::ofstream out_;
};

// ---- STEP -------------------------------------------------------------------------------------------

class StepWriter {
 public:
  StepWriter(std::ostream& out, StepSchema schema) : out_(out), schema_(schema) {}

  void header(const std::string& name) {
    const bool ap214 = schema_ == StepSchema::ap214;
    out_ << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('citymorph buildings, one solid per building'),'2;1');\n"
         << "FILE_NAME('" << name << "','2000-01-01T00:00:00',(''),(''),'citymorph','citymorph','');\n"
         << "FILE_SCHEMA(('" << (ap214 ? "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }" : "CONFIG_CONTROL_DESIGN")
         << "'));\nENDSEC;\nDATA;\n";
    const long app = emit(ap214 ? "APPLICATION_CONTEXT('automotive design')"
                                : "APPLICATION_CONTEXT('configuration controlled 3D designs of mechanical parts and assemblies')");
    emit(ap214 ? "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000," + ref(app) + ")"
               : "APPLICATION_PROTOCOL_DEFINITION('international standard','config_control_design',1994," + ref(app) + ")");
    const long pc = emit("PRODUCT_CONTEXT(''," + ref(app) + ",'mechanical')");
    const long pdc = emit("PRODUCT_DEFINITION_CONTEXT('part definition'," + ref(app) + ",'design')");
    const long product = emit("PRODUCT('" + name + "','" + name + "',''," + "(" + ref(pc) + "))");
    const long pdf = emit("PRODUCT_DEFINITION_FORMATION('',''," + ref(product) + ")");
    const long pd = emit("PRODUCT_DEFINITION('design',''," + ref(pdf) + "," + ref(pdc) + ")");
    shape_ = emit("PRODUCT_DEFINITION_SHAPE(''," + std::string("''") + "," + ref(pd) + ")");
    const long metre = emit("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT($,.METRE.))");
    const long radian = emit("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
    const long sr = emit("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
    const long tol = emit("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-06)," + ref(metre) +
                          ",'distance_accuracy_value','confusion accuracy')");
    context_ = emit("(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((" + ref(tol) +
                    "))GLOBAL_UNIT_ASSIGNED_CONTEXT((" + ref(metre) + "," + ref(radian) + "," + ref(sr) +
                    "))REPRESENTATION_CONTEXT('',''))");
  }

  void solid(const Solid& s) {
    std::vector<long> vertex(s.vertices.size());
    for (std::size_t i = 0; i < s.vertices.size(); ++i) vertex[i] = emit("VERTEX_POINT(''," + ref(point(s.vertices[i])) + ")");
    std::map<std::pair<std::size_t, std::size_t>, long> edge;
    for (const SolidEdge& e : solid_edges(s)) {
      const auto &p = s.vertices[e.a], &q = s.vertices[e.b];
      const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2], len = std::sqrt(dx * dx + dy * dy + dz * dz);
      const long dir = direction({dx / len, dy / len, dz / len});
      const long vec = emit("VECTOR(''," + ref(dir) + "," + real(len) + ")");
      const long line = emit("LINE(''," + ref(point(p)) + "," + ref(vec) + ")");
      edge[{e.a, e.b}] = emit("EDGE_CURVE(''," + ref(vertex[e.a]) + "," + ref(vertex[e.b]) + "," + ref(line) + ",.T.)");
    }
    std::string faces;
    for (const PlanarFace& f : s.faces) {
      std::string bounds;
      for (std::size_t l = 0; l < f.loops.size(); ++l) {
        const auto& loop = f.loops[l];
        std::string oriented;
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const std::size_t a = loop[i], b = loop[(i + 1) % loop.size()];
          const long e = edge.at({std::min(a, b), std::max(a, b)});
          const long oe = emit("ORIENTED_EDGE('',*,*," + ref(e) + "," + (a < b ? ".T." : ".F.") + ")");
          oriented += (i ? "," : "") + ref(oe);
        }
        const long el = emit("EDGE_LOOP('',(" + oriented + "))");
        const long bound = emit(std::string(l == 0 ? "FACE_OUTER_BOUND" : "FACE_BOUND") + "(''," + ref(el) + ",.T.)");
        bounds += (l ? "," : "") + ref(bound);
      }
      const auto& origin = s.vertices[f.loops[0][0]];
      const std::array<double, 3> ref_dir = std::abs(f.normal[2]) > 0.9 ? std::array<double, 3>{1, 0, 0}
                                                                          : std::array<double, 3>{0, 0, 1};
      const long axis = emit("AXIS2_PLACEMENT_3D(''," + ref(point(origin)) + "," + ref(direction(f.normal)) + "," +
                             ref(direction(ref_dir)) + ")");
      const long plane = emit("PLANE(''," + ref(axis) + ")");
      const long face = emit("ADVANCED_FACE('',(" + bounds + ")," + ref(plane) + ",.T.)");
      faces += (faces.empty() ? "" : ",") + ref(face);
    }
    const long shell = emit("CLOSED_SHELL('',(" + faces + "))");
    solids_.push_back(emit("MANIFOLD_SOLID_BREP('" + s.name + "'," + ref(shell) + ")"));
  }

  void footer() {
    std::string items;
    for (long id : solids_) items += (items.empty() ? "" : ",") + ref(id);
    const long rep = emit(std::string(schema_ == StepSchema::ap214 ? "ADVANCED_BREP_SHAPE_REPRESENTATION"
                                                                    : "ADVANCED_BREP_SHAPE_REPRESENTATION") +
                          "('',(" + items + ")," + ref(context_) + ")");
    emit("SHAPE_DEFINITION_REPRESENTATION(" + ref(shape_) + "," + ref(rep) + ")");
    out_ << "ENDSEC;\nEND-ISO-10303-21;\n";
  }

 private:
  static std::string ref(long id) { return "#" + std::to_string(id); }
  long emit(const std::string& entity) {
    out_ << '#' << ++next_ << '=' << entity << ";\n";
    return next_;
  }
  long point(const std::array<double, 3>& p) {
    return emit("CARTESIAN_POINT('',(" + real(p[0]) + "," + real(p[1]) + "," + real(p[2]) + "))");
  }
  long direction(const std::array<double, 3>& d) {
    return emit("DIRECTION('',(" + real(d[0]) + "," + real(d[1]) + "," + real(d[2]) + "))");
  }

  std::ostream& out_;
  StepSchema schema_;
  long next_ = 0, shape_ = 0, context_ = 0;
  std::vector<long> solids_;
};

}  // namespace

bool is_cad_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp";
}

void write_cad(const CityModel& model, const std::string& path, StepSchema schema) {
  const std::string ext = lower_extension(path);
  Output out(path);
  if (ext == ".step" || ext == ".stp") {
    StepWriter w(out.stream(), schema);
    w.header(std::filesystem::path(path).stem().string());
    for (const Building& b : model.buildings) w.solid(extrude(b));
    w.footer();
  } else {
    throw std::runtime_error(path + ": unknown CAD format");
  }
  out.close();
}

}  // namespace citymorph::io
