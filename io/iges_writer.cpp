#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/cad_format.h"
#include "io/frame.h"

namespace citymorph::io {

using solids::PlanarFace;
using solids::Solid;
using solids::SolidEdge;

namespace {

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

}  // namespace

void set_iges_line_limit_for_tests(long lines) { iges_line_limit = lines > 0 ? std::min(lines, kIgesMaxLines) : kIgesMaxLines; }

void write_iges(std::ostream& out, const std::string& path, const std::string& name, const EachSolid& each,
                const std::vector<std::string>& notes) {
  TemporaryFile parameters(path + ".parameters.tmp");
  IgesWriter w(out, parameters);
  double max_coordinate = 0;
  each([&](const Solid& s) {
    for (const auto& v : s.vertices)
      for (double c : v) max_coordinate = std::max(max_coordinate, std::abs(c));
    w.solid(s);
  });
  w.finish(name, max_coordinate, notes);
}

std::vector<std::string> read_iges_notes(std::istream& in) {
  std::vector<std::string> notes;
  std::string line;
  bool first = true;
  while (std::getline(in, line) && line.size() >= 73 && line[72] == 'S') {
    std::string text = line.substr(0, 72);
    text.erase(text.find_last_not_of(' ') + 1);
    if (first) {
      if (text != kIgesFirstStartLine) return notes;
      first = false;
    } else if (text.rfind("  ", 0) == 0 && !notes.empty()) {
      notes.back().append(" ").append(text, 2);  // a note's continuation line
    } else {
      notes.push_back(text);
    }
  }
  return notes;
}

}  // namespace citymorph::io
