// A STEP file cut into parts that OpenCASCADE can read one at a time (in separate processes: its readers are not
// thread-safe). Each part is a STEP file of its own: the header, every entity that belongs to no solid (units,
// context, product), the entities of its own solids, and the one representation rewritten to list only those.
// A solid's entities are all it refers to, directly or not; one reached from two solids goes into both parts.
// Possible when every solid (MANIFOLD_SOLID_BREP, BREP_WITH_VOIDS) is an item of one representation and nothing
// else refers into the solids, as in the files citymorph writes; otherwise the file is read whole.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace citymorph::io {

struct StepParts {
  struct Part {
    std::size_t first_solid = 0, solids = 0;  // the part's solids, in the representation's order (from 0)
    std::vector<std::pair<std::uint64_t, std::uint64_t>> spans;  // byte ranges [begin, end) of its entities
    std::string representation;  // the representation's record, listing this part's solids only
  };
  std::string path;
  std::uint64_t data_begin = 0;  // the header: bytes [0, data_begin), up to and with "DATA;"
  std::uint64_t data_end = 0;    // the trailer: from "ENDSEC;" of the data section to the end
  std::uint64_t size = 0;
  std::size_t solids = 0;
  std::vector<Part> parts;
};

// The file cut into parts of about `part_bytes` of solid entities each (whole solids; at least one part), or
// std::nullopt when the file is not laid out as above or cannot be scanned. Reads the file once.
std::optional<StepParts> split_step(const std::string& path, std::uint64_t part_bytes);

// The text of part k, a STEP file: read from the file again. Throws std::runtime_error naming the file.
std::string step_part_text(const StepParts& parts, std::size_t k);

}  // namespace citymorph::io
