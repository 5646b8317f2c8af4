// What the CAD writers share (io/step_writer.cpp, io/iges_writer.cpp, io/mesh_writer.cpp; io/cad_writers.cpp picks
// one by the file's extension): numbers as STEP and IGES write them, a buffered output file, the solids to write as
// a stream, and each format's writer and the reader of the notes it leaves in its header. Internal to io/.
#pragma once

#include <fstream>
#include <functional>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/solids/extrude.h"
#include "io/cad_writers.h"

namespace citymorph::io {

// Appends the shortest text that reads back as the same double, in the form STEP and IGES want ("1.",
// "2.5E-07").
void append_real(std::string& out, double v);
std::string real(double v);

// An output file, buffered; close() throws when not everything reached it.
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

// Calls its argument with every solid to write, in order.
using EachSolid = std::function<void(const std::function<void(const solids::Solid&)>&)>;

// The first line of the notes each format's header holds: how read_cad_notes knows a file written here.
constexpr const char* kStepFirstDescription = "citymorph buildings as manifold solid B-reps";
constexpr const char* kIgesFirstStartLine = "citymorph: buildings as manifold solid B-reps (entity 186); metres";

// Each format's writer, streaming every solid `each` gives to `out`; `name` is the file's stem, `notes` (the frame)
// go where the format has room for text. IGES keeps its parameter data in a temporary file beside `path` until the
// directory is written.
void write_step(std::ostream& out, StepSchema schema, const std::string& name, const EachSolid& each,
                const std::vector<std::string>& notes);
void write_iges(std::ostream& out, const std::string& path, const std::string& name, const EachSolid& each,
                const std::vector<std::string>& notes);
void write_stl(std::ostream& out, const EachSolid& each, const VertexMap* to_frame = nullptr);
void write_obj(std::ostream& out, const EachSolid& each, const std::vector<std::string>& notes);

// The notes in the header of a STEP or an IGES file written here (read from its start), as they were given.
std::vector<std::string> read_step_notes(std::istream& in);
std::vector<std::string> read_iges_notes(std::istream& in);

}  // namespace citymorph::io
