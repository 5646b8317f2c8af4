#include "io/cad_writers.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/solids/extrude.h"
#include "core/solids/solids_stage.h"
#include "core/solids/triangulate.h"
#include "io/frame.h"

namespace citymorph::io {

using solids::for_each_solid;
using solids::PlanarFace;
using solids::Solid;
using solids::SolidEdge;
using solids::WallSplits;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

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

constexpr const char* kStepFirstDescription = "citymorph buildings as manifold solid B-reps";
constexpr const char* kIgesFirstStartLine = "citymorph: buildings as manifold solid B-reps (entity 186); metres";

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

// ---- IGES 5.3 ---------------------------------------------------------------------------------------
// Fixed 80-column records. The directory (D) precedes the parameter data (P) but points into it, and is known
// only when every solid is written: the parameter data goes to a temporary file beside the output while the
// directory entries are collected, then the start, global and directory sections are written and the parameter
// data copied after them. Nothing of the size of the file is held in memory; the solids are made once.

// A face's boundary name as IGES's directory entry gives it: a label of at most 8 characters and a subscript
// ("building_12" -> BUILDING 12, "inlet" -> INLET 0).
struct IgesName {
  const char* label = "";
  int subscript = 0;
};
IgesName iges_name(const std::string& name) {
  static const std::map<std::string, const char*> labels = {{"inlet", "INLET"},   {"outlet", "OUTLET"},
                                                            {"sides", "SIDES"},   {"top", "TOP"},
                                                            {"ground", "GROUND"}, {"building", "BUILDING"},
                                                            {"group", "GROUP"}};
  const std::size_t bar = name.find('_');
  const auto it = labels.find(name.substr(0, bar));
  if (it == labels.end()) return {};
  return {it->second, bar == std::string::npos ? 0 : std::atoi(name.c_str() + bar + 1)};
}

// IGES numbers each section's lines in 7 columns: at most 9,999,999 lines (lower in tests).
constexpr long kIgesMaxLines = 9'999'999;
long iges_line_limit = kIgesMaxLines;

// A file removed when this goes out of scope (on success, after its content was copied; on failure, too). On
// failure it is removed still open, which Linux allows; what the stream then flushes goes nowhere.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)), out_(path_) {}
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  std::ofstream& stream() { return out_.stream(); }
  // Appends everything written so far to `to`.
  void copy_to(std::ostream& to) {
    out_.close();
    std::ifstream in(path_, std::ios::binary);
    if (in.peek() != std::ifstream::traits_type::eof()) to << in.rdbuf();
    if (!in || !to) throw std::runtime_error(path_ + ": copying a temporary file failed");
  }

 private:
  std::string path_;
  Output out_;
};

class IgesWriter {
 public:
  // `parameters`: where the parameter data waits until the directory is written.
  IgesWriter(std::ostream& out, TemporaryFile& parameters) : out_(out), parameters_(parameters) {}

  void solid(const Solid& s) {
    // One vertex list and one edge list per solid; lines as the edges' model curves.
    const std::vector<SolidEdge> edges = solid_edges(s);
    std::vector<long> lines(edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const auto &p = s.vertices[edges[i].a], &q = s.vertices[edges[i].b];
      begin(110);
      for (double c : {p[0], p[1], p[2], q[0], q[1], q[2]}) add_real(c);
      lines[i] = entity(110, 0);
    }
    begin(502);
    add(static_cast<long>(s.vertices.size()));
    for (const auto& v : s.vertices)
      for (double c : v) add_real(c);
    const long vertex_list = entity(502, 1);
    begin(504);
    add(static_cast<long>(edges.size()));
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> edge_index;  // 1-based
    for (std::size_t i = 0; i < edges.size(); ++i) {
      add(lines[i]);
      add(vertex_list);
      add(static_cast<long>(edges[i].a + 1));
      add(vertex_list);
      add(static_cast<long>(edges[i].b + 1));
      edge_index[{edges[i].a, edges[i].b}] = i + 1;
    }
    const long edge_list = entity(504, 1);
    std::vector<long> faces;
    for (const PlanarFace& f : s.faces) {
      const auto& o = s.vertices[f.loops[0][0]];
      begin(116);
      for (double c : o) add_real(c);
      const long point = entity(116, 0);
      begin(123);
      for (double c : f.normal) add_real(c);
      const long normal = entity(123, 0);
      begin(190);
      add(point);
      add(normal);
      const long plane = entity(190, 0);
      std::vector<long> loops;
      for (const auto& loop : f.loops) {
        begin(508);
        add(static_cast<long>(loop.size()));
        for (std::size_t i = 0; i < loop.size(); ++i) {
          const std::size_t a = loop[i], b = loop[(i + 1) % loop.size()];
          add(0);
          add(edge_list);
          add(static_cast<long>(edge_index.at({std::min(a, b), std::max(a, b)})));
          add(a < b ? 1 : 0);
          add(0);
        }
        loops.push_back(entity(508, 1));
      }
      begin(510);
      add(plane);
      add(static_cast<long>(loops.size()));
      add(1);
      for (long l : loops) add(l);
      const IgesName name = iges_name(f.name);
      faces.push_back(entity(510, 1, false, name.label, name.subscript));
    }
    begin(514);
    add(static_cast<long>(faces.size()));
    for (long f : faces) add(f), add(1);
    const long shell_de = entity(514, 1);
    begin(186);
    add(shell_de);
    add(1);
    add(0);
    entity(186, 0, /*independent=*/true, s.group ? "GROUP" : "BUILDING", s.building);
  }

  // After the last solid: writes the start, global and directory sections, the parameter data and the terminate
  // line.
  // `notes` (the frame) follow the first line of the start section, wrapped at its 72 columns, a note's
  // continuation lines indented by two spaces (read_cad_notes joins them again).
  void finish(const std::string& name, double max_coordinate, const std::vector<std::string>& notes) {
    record(kIgesFirstStartLine, 'S', ++s_);
    for (const std::string& note : notes) {
      const std::vector<std::string> lines = wrap_words(note, 70);
      for (std::size_t i = 0; i < lines.size(); ++i) record((i ? "  " : "") + lines[i], 'S', ++s_);
    }
    auto hollerith = [](const std::string& t) { return std::to_string(t.size()) + "H" + t; };
    // The product and file names as printable ASCII, cut to fit a 72-column line (a long file name once made
    // global lines wider than IGES's 80 columns).
    const std::string id = printable_ascii(name.substr(0, 48));
    const std::vector<std::string> global = {
        "1H,", "1H;", hollerith(id), hollerith(id + ".igs"), hollerith("citymorph"), hollerith("citymorph 0.1"),
        "32", "38", "6", "308", "15", hollerith(id), "1.", "6", hollerith("M"), "1", "1.", hollerith("20000101.000000"),
        "1.E-06", real(max_coordinate), hollerith("citymorph"), hollerith("citymorph"), "11", "0", hollerith("20000101.000000")};
    for (const std::string& line : wrap(global, 72)) record(line, 'G', ++g_);
    long parameter_lines = 0;
    for (const Entry& e : entries_) parameter_lines += e.lines;
    for (long lines : {2 * static_cast<long>(entries_.size()), parameter_lines})
      if (lines > iges_line_limit)
        throw std::runtime_error("IGES numbers a section's lines in 7 columns: " + std::to_string(lines) +
                                 " lines are more than its limit of " + std::to_string(iges_line_limit) +
                                 " (write STEP, or fewer solids per file)");
    std::string directory;
    long de = 1, first_p = 1;
    for (const Entry& e : entries_) {
      // Status: visible, independent (solids) or physically dependent (their parts), geometry.
      for (long v : {static_cast<long>(e.type), first_p, 0L, 0L, 0L, 0L, 0L, 0L}) field(directory, v);
      directory += e.independent ? "00000000" : "00010000";
      directory += 'D';
      field(directory, de, 7);
      directory += '\n';
      for (long v : {static_cast<long>(e.type), 0L, 0L, e.lines, static_cast<long>(e.form)}) field(directory, v);
      directory.append(16, ' ');
      field(directory, e.name);
      field(directory, e.subscript);
      directory += 'D';
      field(directory, de + 1, 7);
      directory += '\n';
      de += 2, first_p += e.lines;
      if (directory.size() > (1u << 20)) out_ << directory, directory.clear();
    }
    out_ << directory;
    parameters_.stream() << pending_;
    pending_.clear();
    parameters_.copy_to(out_);
    char t[128];  // 80 columns: every count is within the line limit (checked above)
    std::snprintf(t, sizeof t, "S%7ldG%7ldD%7ldP%7ld%40sT%7d\n", s_, g_, 2 * static_cast<long>(entries_.size()), p_,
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

  // Splits text into lines of at most `width` characters at spaces (a word longer than a line is cut).
  static std::vector<std::string> wrap_words(const std::string& text, std::size_t width) {
    std::vector<std::string> lines;
    std::string line, word;
    std::istringstream words(text);
    while (words >> word) {
      while (word.size() > width) {
        if (!line.empty()) lines.push_back(line), line.clear();
        lines.push_back(word.substr(0, width));
        word.erase(0, width);
      }
      if (!line.empty() && line.size() + 1 + word.size() > width) lines.push_back(line), line.clear();
      if (!line.empty()) line += ' ';
      line += word;
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
  }

  void record(const std::string& text, char section, long seq) {
    char line[128];  // 80 columns and the newline for texts up to 72 characters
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

  // The parameters of the next entity, as tokens in one buffer: begin(type), add..., entity(type, form).
  void begin(int type) {
    tokens_.clear();
    token_ends_.clear();
    add(type);
  }
  void add(long v) {
    char buf[24];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    tokens_.append(buf, static_cast<std::size_t>(end - buf));
    token_ends_.push_back(tokens_.size());
  }
  void add_real(double v) {
    append_real(tokens_, v);
    token_ends_.push_back(tokens_.size());
  }

  long entity(int type, int form, bool independent = false, const char* name = "", int subscript = 0) {
    const long de = directory_lines_ + 1;
    // Parameter lines: tokens separated by ',' and ended by ';', at most 64 columns, then the entity's
    // directory pointer and the sequence number.
    long lines = 0;
    std::size_t line_start = pending_.size(), start = 0;
    auto end_line = [&] {
      pending_.append(64 - (pending_.size() - line_start), ' ');
      field(pending_, de);
      pending_ += 'P';
      field(pending_, ++p_, 7);
      pending_ += '\n';
      ++lines;
      line_start = pending_.size();
    };
    for (std::size_t i = 0; i < token_ends_.size(); ++i) {
      const std::size_t length = token_ends_[i] - start + 1;
      if (pending_.size() - line_start + length > 64) end_line();
      pending_.append(tokens_, start, token_ends_[i] - start);
      pending_ += i + 1 < token_ends_.size() ? ',' : ';';
      start = token_ends_[i];
    }
    end_line();
    directory_lines_ += 2;
    entries_.push_back({type, form, lines, independent, name, subscript});
    if (pending_.size() > (1u << 20)) {
      parameters_.stream() << pending_;
      pending_.clear();
    }
    return de;
  }

  struct Entry {
    int type, form;
    long lines;
    bool independent;
    const char* name;
    int subscript;
  };

  std::ostream& out_;
  TemporaryFile& parameters_;
  std::vector<Entry> entries_;  // every entity written
  std::string pending_;        // parameter lines not yet written
  std::string tokens_;         // the next entity's parameters, back to back
  std::vector<std::size_t> token_ends_;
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

Mesh mesh_of(const Solid& s) {
  Mesh m{s.vertices, {}};
  for (const PlanarFace& face : s.faces) {
    if (face.normal[2] == 0) continue;
    // A floor or roof: its loops as a footprint seen from above (a floor's run the other way), triangulated.
    const bool downwards = face.normal[2] < 0;
    std::map<std::pair<double, double>, std::size_t> index;
    std::vector<Ring> rings;
    for (const auto& loop : face.loops) {
      Ring ring;
      for (std::size_t v : loop) {
        ring.push_back(Point(m.vertices[v][0], m.vertices[v][1]));
        index[{m.vertices[v][0], m.vertices[v][1]}] = v;
      }
      if (downwards) ring.reverse_orientation();
      rings.push_back(std::move(ring));
    }
    const Footprint footprint(rings.front(), rings.begin() + 1, rings.end());
    for (const auto& t : solids::triangulate(footprint)) {
      std::array<std::size_t, 3> tri;
      for (int k = 0; k < 3; ++k) tri[downwards ? 2 - k : k] = index.at({t[k].x(), t[k].y()});
      m.triangles.push_back(tri);
    }
  }
  // Walls: the loop is a@lo, b@lo, up the b side to b@hi, a@hi, down the a side. Triangulate as a ladder
  // between the two sides, so split vertical edges stay shared with the neighbouring walls.
  for (const PlanarFace& face : s.faces) {
    if (face.normal[2] != 0) continue;
    const auto& q = face.loops[0];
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

// Calls its argument with every solid to write, in order.
using EachSolid = std::function<void(const std::function<void(const Solid&)>&)>;

EachSolid plan_solids_of(const CityModel& model, const std::vector<SolidUnit>& plan, const WallSplits* splits) {
  return [&model, &plan, splits](const std::function<void(const Solid&)>& fn) { for_each_solid(model, plan, splits, fn); };
}

void write_stl(std::ostream& out, const EachSolid& each, const VertexMap* to_frame = nullptr) {
  each([&](const Solid& s) {
    Mesh m = mesh_of(s);
    if (to_frame)
      for (auto& v : m.vertices) v = (*to_frame)(v);
    out << "solid " << s.name << '\n';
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
    out << "endsolid " << s.name << '\n';
  });
}

void write_obj(std::ostream& out, const EachSolid& each, const std::vector<std::string>& notes) {
  out << "# citymorph: one object per solid\n";
  for (const std::string& note : notes) out << "# " << note << '\n';
  std::size_t offset = 1;
  each([&](const Solid& s) {
    const Mesh m = mesh_of(s);
    out << "o " << s.name << '\n';
    for (const auto& v : m.vertices) out << "v " << real(v[0]) << ' ' << real(v[1]) << ' ' << real(v[2]) << '\n';
    for (const auto& t : m.triangles) out << "f " << t[0] + offset << ' ' << t[1] + offset << ' ' << t[2] + offset << '\n';
    offset += m.vertices.size();
  });
}

// The solids in the format the extension names.
// `notes` (the frame) go where the format has room for text: STEP's file description, IGES's start section, OBJ's
// comments; ASCII STL has none (its solid names are the patch names meshers read).
void write_each(const std::string& path, StepSchema schema, const EachSolid& each,
                const std::vector<std::string>& notes) {
  const std::string ext = lower_extension(path);
  Output out(path);
  if (ext == ".step" || ext == ".stp") {
    StepWriter w(out.stream(), schema);
    w.header(std::filesystem::path(path).stem().string(), notes);
    each([&](const Solid& s) { w.solid(s); });
    w.footer();
  } else if (ext == ".igs" || ext == ".iges") {
    TemporaryFile parameters(path + ".parameters.tmp");
    IgesWriter w(out.stream(), parameters);
    double max_coordinate = 0;
    each([&](const Solid& s) {
      for (const auto& v : s.vertices)
        for (double c : v) max_coordinate = std::max(max_coordinate, std::abs(c));
      w.solid(s);
    });
    w.finish(std::filesystem::path(path).stem().string(), max_coordinate, notes);
  } else if (ext == ".stl") {
    write_stl(out.stream(), each);
  } else if (ext == ".obj") {
    write_obj(out.stream(), each, notes);
  } else {
    throw std::runtime_error(path + ": unknown CAD format");
  }
  out.close();
}

// Writes through `write`, and removes the file when that fails: never a truncated file left behind.
template <typename Write>
void write_or_remove(const std::string& path, Write write) {
  try {
    write();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    throw;
  }
}

}  // namespace

void set_iges_line_limit_for_tests(long lines) { iges_line_limit = lines > 0 ? std::min(lines, kIgesMaxLines) : kIgesMaxLines; }

bool is_cad_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges" || ext == ".stl" || ext == ".obj";
}

void write_cad(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               StepSchema schema, Walls walls, const Ticker& tick) {
  std::optional<WallSplits> split_walls;
  if (walls == Walls::conforming) split_walls.emplace(model);
  const WallSplits* splits = split_walls ? &*split_walls : nullptr;
  EachSolid each = plan_solids_of(model, plan, splits);
  if (tick) {  // counts the solids written
    const std::size_t total = solids::solid_count(plan);
    each = [&model, &plan, splits, &tick, total](const std::function<void(const Solid&)>& fn) {
      std::size_t done = 0;
      for_each_solid(model, plan, splits, [&](const Solid& s) {
        fn(s);
        if (++done % 64 == 0 || done == total) tick(done, total);
      });
    };
  }
  write_or_remove(path, [&] { write_each(path, schema, each, frame_notes(model.frame)); });
}

void write_cad(const std::vector<Solid>& list, const std::string& path, const std::vector<std::string>& notes,
               StepSchema schema) {
  write_or_remove(path, [&] {
    write_each(
        path, schema,
        [&list](const std::function<void(const Solid&)>& fn) {
          for (const Solid& s : list) fn(s);
        },
        notes);
  });
}

void write_stl(const CityModel& model, const std::vector<SolidUnit>& plan, const std::string& path,
               const VertexMap& to_frame) {
  const WallSplits splits(model);
  write_or_remove(path, [&] {
    Output out(path);
    write_stl(out.stream(), plan_solids_of(model, plan, &splits), &to_frame);
    out.close();
  });
}

std::vector<std::string> read_cad_notes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> notes;
  const std::string ext = lower_extension(path);
  if (ext == ".step" || ext == ".stp") {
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
  } else if (ext == ".igs" || ext == ".iges") {
    std::string line;
    bool first = true;
    while (std::getline(in, line) && line.size() >= 73 && line[72] == 'S') {
      std::string text = line.substr(0, 72);
      text.erase(text.find_last_not_of(' ') + 1);
      if (first) {
        if (text != kIgesFirstStartLine) return notes;
        first = false;
      } else if (text.rfind("  ", 0) == 0 && !notes.empty()) {
        notes.back() += " " + text.substr(2);
      } else {
        notes.push_back(text);
      }
    }
  }
  return notes;
}

void write_cad(const CityModel& model, const std::string& path, StepSchema schema, Walls walls) {
  write_cad(model, solids::plan_solids(model, false), path, schema, walls);
}

}  // namespace citymorph::io
