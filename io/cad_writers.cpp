#include "io/cad_writers.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/extrude.h"
#include "core/triangulate.h"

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

// ---- IGES 5.3 ---------------------------------------------------------------------------------------
// Fixed 80-column records. The directory (D) precedes the parameter data (P) but points into it, so the
// parameter data streams to a temporary file while the directory, 160 bytes an entity, stays in memory.

class IgesWriter {
 public:
  explicit IgesWriter(std::ostream& out) : out_(out), params_(std::tmpfile()) {
    if (!params_) throw std::runtime_error("IGES: cannot open a temporary file");
  }
  ~IgesWriter() {
    if (params_) std::fclose(params_);
  }

  void solid(const Solid& s) {
    // One vertex list and one edge list per solid; lines as the edges' model curves.
    std::vector<double> coords;
    for (const auto& v : s.vertices) coords.insert(coords.end(), v.begin(), v.end());
    std::vector<std::string> vl{"502", std::to_string(s.vertices.size())};
    for (double c : coords) vl.push_back(real(c));
    const std::vector<SolidEdge> edges = solid_edges(s);
    std::vector<long> lines;
    for (const SolidEdge& e : edges) {
      const auto &p = s.vertices[e.a], &q = s.vertices[e.b];
      lines.push_back(entity(110, 0, {"110", real(p[0]), real(p[1]), real(p[2]), real(q[0]), real(q[1]), real(q[2])}));
    }
    const long vertex_list = entity(502, 1, vl);
    std::vector<std::string> el{"504", std::to_string(edges.size())};
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> edge_index;  // 1-based
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const std::string v = std::to_string(vertex_list);
      el.insert(el.end(), {std::to_string(lines[i]), v, std::to_string(edges[i].a + 1), v, std::to_string(edges[i].b + 1)});
      edge_index[{edges[i].a, edges[i].b}] = i + 1;
    }
    const long edge_list = entity(504, 1, el);
    std::vector<std::string> shell{"514", std::to_string(s.faces.size())};
    for (const PlanarFace& f : s.faces) {
      const auto& o = s.vertices[f.loops[0][0]];
      const long point = entity(116, 0, {"116", real(o[0]), real(o[1]), real(o[2])});
      const long normal = entity(123, 0, {"123", real(f.normal[0]), real(f.normal[1]), real(f.normal[2])});
      const long plane = entity(190, 0, {"190", std::to_string(point), std::to_string(normal)});
      std::vector<std::string> face{"510", std::to_string(plane), std::to_string(f.loops.size()), "1"};
      for (const auto& loop : f.loops) {
        std::vector<std::string> lp{"508", std::to_string(loop.size())};
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const std::size_t a = loop[i], b = loop[(i + 1) % loop.size()];
          const std::size_t k = edge_index.at({std::min(a, b), std::max(a, b)});
          lp.insert(lp.end(), {"0", std::to_string(edge_list), std::to_string(k), a < b ? "1" : "0", "0"});
        }
        face.push_back(std::to_string(entity(508, 1, lp)));
      }
      shell.push_back(std::to_string(entity(510, 1, face)));
      shell.push_back("1");
    }
    const long shell_de = entity(514, 1, shell);
    entity(186, 0, {"186", std::to_string(shell_de), "1", "0"}, /*independent=*/true, "BUILDING", s.building);
  }

  void finish(const std::string& name, double max_coordinate) {
    std::vector<std::string> start{"citymorph: one manifold solid B-rep (entity 186) per building; metres"};
    for (const std::string& line : start) record(line, 'S', ++s_);
    auto hollerith = [](const std::string& t) { return std::to_string(t.size()) + "H" + t; };
    const std::vector<std::string> global = {
        "1H,", "1H;", hollerith(name), hollerith(name + ".igs"), hollerith("citymorph"), hollerith("citymorph 0.1"),
        "32", "38", "6", "308", "15", hollerith(name), "1.", "6", hollerith("M"), "1", "1.", hollerith("20000101.000000"),
        "1.E-06", real(max_coordinate), hollerith("citymorph"), hollerith("citymorph"), "11", "0", hollerith("20000101.000000")};
    for (const std::string& line : wrap(global, 72)) record(line, 'G', ++g_);
    out_ << directory_;
    flush_params();
    std::fflush(params_);
    std::rewind(params_);
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, params_)) > 0;) out_.write(buf, static_cast<std::streamsize>(n));
    char t[81];
    std::snprintf(t, sizeof t, "S%7ldG%7ldD%7ldP%7ld%40sT%7d\n", s_, g_, directory_lines_, p_,
                  "", 1);
    out_ << t;
  }

 private:
  // Splits parameters into lines of at most `width` characters, ending with the record delimiter.
  static std::vector<std::string> wrap(const std::vector<std::string>& items, std::size_t width) {
    std::vector<std::string> lines{""};
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string token = items[i] + (i + 1 < items.size() ? "," : ";");
      if (lines.back().size() + token.size() > width) lines.emplace_back();
      lines.back() += token;
    }
    return lines;
  }

  void record(const std::string& text, char section, long seq) {
    char line[82];
    std::snprintf(line, sizeof line, "%-72s%c%7ld\n", text.c_str(), section, seq);
    out_ << line;
  }

  // Appends `v` right-justified in `width` columns.
  static void field(std::string& out, long v, int width = 8) {
    char buf[24];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    out.append(static_cast<std::size_t>(std::max<long>(0, width - (end - buf))), ' ');
    out.append(buf, end);
  }
  static void field(std::string& out, const std::string& text, int width = 8) {
    out.append(static_cast<std::size_t>(std::max<long>(0, width - static_cast<long>(text.size()))), ' ');
    out += text;
  }

  long entity(int type, int form, const std::vector<std::string>& params, bool independent = false,
              const std::string& name = "", int subscript = 0) {
    const long de = directory_lines_ + 1;
    const long first_p = p_ + 1;
    const std::vector<std::string> lines = wrap(params, 64);
    for (const std::string& l : lines) {
      pending_ += l;
      pending_.append(64 - l.size(), ' ');
      field(pending_, de);
      pending_ += 'P';
      field(pending_, ++p_, 7);
      pending_ += '\n';
    }
    if (pending_.size() > (1u << 20)) flush_params();
    // Status: visible, independent (solids) or physically dependent (their parts), geometry.
    for (long v : {static_cast<long>(type), first_p, 0L, 0L, 0L, 0L, 0L, 0L}) field(directory_, v);
    directory_ += independent ? "00000000" : "00010000";
    directory_ += 'D';
    field(directory_, de, 7);
    directory_ += '\n';
    for (long v : {static_cast<long>(type), 0L, 0L, static_cast<long>(lines.size()), static_cast<long>(form)})
      field(directory_, v);
    directory_.append(16, ' ');
    field(directory_, name);
    field(directory_, subscript);
    directory_ += 'D';
    field(directory_, de + 1, 7);
    directory_ += '\n';
    directory_lines_ += 2;
    return de;
  }

  void flush_params() {
    if (std::fwrite(pending_.data(), 1, pending_.size(), params_) != pending_.size())
      throw std::runtime_error("IGES: cannot write the temporary file");
    pending_.clear();
  }

  std::ostream& out_;
  std::FILE* params_;
  std::string pending_;     // parameter lines not yet in the temporary file
  std::string directory_;   // the D section
  long directory_lines_ = 0;
  long s_ = 0, g_ = 0, p_ = 0;
};

// ---- STL and OBJ ------------------------------------------------------------------------------------
// Triangle meshes of the same solids: roof and floor by constrained Delaunay triangulation, each wall two
// triangles; vertices shared within a solid, so every mesh is closed and consistently oriented outwards.

struct Mesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<std::size_t, 3>> triangles;  // counter-clockwise seen from outside
};

Mesh mesh_of(const Building& b, const WallSplits* splits) {
  const Solid s = extrude(b, splits);
  Mesh m{s.vertices, {}};
  std::map<std::pair<double, double>, std::size_t> bottom_index, top_index;
  for (std::size_t i = 0; i < s.vertices.size(); ++i)
    (s.vertices[i][2] == b.base ? bottom_index : top_index)[{s.vertices[i][0], s.vertices[i][1]}] = i;
  for (const auto& t : triangulate(b.footprint)) {
    std::array<std::size_t, 3> up, down;
    for (int k = 0; k < 3; ++k) {
      up[k] = top_index.at({t[k].x(), t[k].y()});
      down[2 - k] = bottom_index.at({t[k].x(), t[k].y()});
    }
    m.triangles.push_back(up);
    m.triangles.push_back(down);
  }
  // Walls: the loop is a@lo, b@lo, up the b side to b@hi, a@hi, down the a side. Triangulate as a ladder
  // between the two sides, so split vertical edges stay shared with the neighbouring walls.
  for (std::size_t f = 2; f < s.faces.size(); ++f) {
    const auto& q = s.faces[f].loops[0];
    const double xa = m.vertices[q[0]][0], ya = m.vertices[q[0]][1];
    std::vector<std::size_t> right, left{q[0]};
    std::size_t k = 1;
    for (; k < q.size() && !(m.vertices[q[k]][0] == xa && m.vertices[q[k]][1] == ya); ++k) right.push_back(q[k]);
    for (std::size_t t = q.size(); t-- > k;) left.push_back(q[t]);  // a side, ascending
    std::size_t i = 0, j = 0;
    while (i + 1 < left.size() || j + 1 < right.size()) {
      const bool step_right = j + 1 < right.size() &&
                              (i + 1 == left.size() || m.vertices[right[j + 1]][2] <= m.vertices[left[i + 1]][2]);
      if (step_right) {
        m.triangles.push_back({left[i], right[j], right[j + 1]});
        ++j;
      } else {
        m.triangles.push_back({left[i], right[j], left[i + 1]});
        ++i;
      }
    }
  }
  return m;
}

void write_stl(std::ostream& out, const CityModel& model, const WallSplits* splits) {
  for (const Building& b : model.buildings) {
    const Mesh m = mesh_of(b, splits);
    out << "solid building_" << b.id << '\n';
    for (const auto& t : m.triangles) {
      const auto &p = m.vertices[t[0]], &q = m.vertices[t[1]], &r = m.vertices[t[2]];
      const double ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2];
      const double vx = r[0] - p[0], vy = r[1] - p[1], vz = r[2] - p[2];
      double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
      if (len > 0) nx /= len, ny /= len, nz /= len;
      out << " facet normal " << real(nx) << ' ' << real(ny) << ' ' << real(nz) << "\n  outer loop\n";
      for (const auto* v : {&p, &q, &r})
        out << "   vertex " << real((*v)[0]) << ' ' << real((*v)[1]) << ' ' << real((*v)[2]) << '\n';
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid building_" << b.id << '\n';
  }
}

void write_obj(std::ostream& out, const CityModel& model, const WallSplits* splits) {
  out << "# citymorph: one object per building, metres, local frame\n";
  std::size_t offset = 1;
  for (const Building& b : model.buildings) {
    const Mesh m = mesh_of(b, splits);
    out << "o building_" << b.id << '\n';
    for (const auto& v : m.vertices) out << "v " << real(v[0]) << ' ' << real(v[1]) << ' ' << real(v[2]) << '\n';
    for (const auto& t : m.triangles) out << "f " << t[0] + offset << ' ' << t[1] + offset << ' ' << t[2] + offset << '\n';
    offset += m.vertices.size();
  }
}

}  // namespace

bool is_cad_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges" || ext == ".stl" || ext == ".obj";
}

void write_cad(const CityModel& model, const std::string& path, StepSchema schema, Walls walls) {
  const std::string ext = lower_extension(path);
  std::optional<WallSplits> split_walls;
  if (walls == Walls::conforming) split_walls.emplace(model);
  const WallSplits* splits = split_walls ? &*split_walls : nullptr;
  Output out(path);
  if (ext == ".step" || ext == ".stp") {
    StepWriter w(out.stream(), schema);
    w.header(std::filesystem::path(path).stem().string());
    for (const Building& b : model.buildings) w.solid(extrude(b, splits));
    w.footer();
  } else if (ext == ".igs" || ext == ".iges") {
    IgesWriter w(out.stream());
    double max_coordinate = 0;
    for (const Building& b : model.buildings) {
      const Solid s = extrude(b, splits);
      for (const auto& v : s.vertices)
        for (double c : v) max_coordinate = std::max(max_coordinate, std::abs(c));
      w.solid(s);
    }
    w.finish(std::filesystem::path(path).stem().string(), max_coordinate);
  } else if (ext == ".stl") {
    write_stl(out.stream(), model, splits);
  } else if (ext == ".obj") {
    write_obj(out.stream(), model, splits);
  } else {
    throw std::runtime_error(path + ": unknown CAD format");
  }
  out.close();
}

}  // namespace citymorph::io
