#include <charconv>
#include <string>
#include <vector>

#include "io/cad_format.h"
#include "io/frame.h"

namespace citymorph::io {

using solids::PlanarFace;
using solids::Solid;
using solids::SolidEdge;

namespace {

// ---- STEP -------------------------------------------------------------------------------------------

// A STEP string's content: an apostrophe doubled, a backslash too, and anything but printable ASCII as '?'.
std::string step_string(const std::string& text) {
  std::string out;
  for (char c : printable_ascii(text)) {
    if (c == '\'' || c == '\\') out += c;
    out += c;
  }
  return out;
}

class StepWriter {
 public:
  StepWriter(std::ostream& out, StepSchema schema) : out_(out), schema_(schema) {}

  // `notes` (the frame) go into the file description after the first line.
  void header(const std::string& file_name, const std::vector<std::string>& notes) {
    const bool ap214 = schema_ == StepSchema::ap214;
    const std::string name = step_string(file_name);
    out_ << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('" << kStepFirstDescription << "'";
    for (const std::string& note : notes) out_ << ",\n  '" << step_string(note) << "'";
    out_ << "),'2;1');\n"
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
          if (i) oriented += ',';
          oriented += ref(oe);
        }
        const long el = emit("EDGE_LOOP('',(" + oriented + "))");
        const long bound = emit(std::string(l == 0 ? "FACE_OUTER_BOUND" : "FACE_BOUND") + "(''," + ref(el) + ",.T.)");
        if (l) bounds += ',';
        bounds += ref(bound);
      }
      const auto& origin = s.vertices[f.loops[0][0]];
      const std::array<double, 3> ref_dir = std::abs(f.normal[2]) > 0.9 ? std::array<double, 3>{1, 0, 0}
                                                                          : std::array<double, 3>{0, 0, 1};
      const long axis = emit("AXIS2_PLACEMENT_3D(''," + ref(point(origin)) + "," + ref(direction(f.normal)) + "," +
                             ref(direction(ref_dir)) + ")");
      const long plane = emit("PLANE(''," + ref(axis) + ")");
      const long face = emit("ADVANCED_FACE('" + f.name + "',(" + bounds + ")," + ref(plane) + ",.T.)");
      if (!faces.empty()) faces += ',';
      faces += ref(face);
    }
    const long shell = emit("CLOSED_SHELL('',(" + faces + "))");
    solids_.push_back(emit("MANIFOLD_SOLID_BREP('" + s.name + "'," + ref(shell) + ")"));
  }

  void footer() {
    std::string items;
    for (long id : solids_) {
      if (!items.empty()) items += ',';
      items += ref(id);
    }
    const long rep = emit(std::string(schema_ == StepSchema::ap214 ? "ADVANCED_BREP_SHAPE_REPRESENTATION"
                                                                    : "ADVANCED_BREP_SHAPE_REPRESENTATION") +
                          "('',(" + items + ")," + ref(context_) + ")");
    emit("SHAPE_DEFINITION_REPRESENTATION(" + ref(shape_) + "," + ref(rep) + ")");
    out_ << "ENDSEC;\nEND-ISO-10303-21;\n";
  }

 private:
  static std::string ref(long id) {
    char buf[24] = "#";
    auto [end, ec] = std::to_chars(buf + 1, buf + sizeof buf, id);
    return std::string(buf, end);
  }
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

void write_step(std::ostream& out, StepSchema schema, const std::string& name, const EachSolid& each,
                const std::vector<std::string>& notes) {
  StepWriter w(out, schema);
  w.header(name, notes);
  each([&](const Solid& s) { w.solid(s); });
  w.footer();
}

std::vector<std::string> read_step_notes(std::istream& in) {
  std::vector<std::string> notes;
  // The file description's strings after the first, up to the end of its list.
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const std::string start = std::string("FILE_DESCRIPTION(('") + kStepFirstDescription + "'";
  std::size_t i = head.find(start);
  if (i == std::string::npos) return notes;
  i += start.size();
  while (i < head.size()) {
    while (i < head.size() && (head[i] == ',' || head[i] == '\n' || head[i] == ' ')) ++i;
    if (i >= head.size() || head[i] != '\'') break;
    std::string text;
    for (++i; i < head.size(); ++i) {
      if (head[i] == '\'' && i + 1 < head.size() && head[i + 1] == '\'') text += head[++i];
      else if (head[i] == '\\' && i + 1 < head.size() && head[i + 1] == '\\') text += head[++i];
      else if (head[i] == '\'') break;
      else text += head[i];
    }
    ++i;
    notes.push_back(text);
  }
  return notes;
}

}  // namespace citymorph::io
