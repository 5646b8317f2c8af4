// The pipelines of the `citymorph` commands, declared once: which stages run, in which order, for which parameters.
// The tool, the tests and the benchmark build their runs here; nothing else assembles a list of stages.
// This is the one library that sees every folder (read and write from io/, simplify from raster/, sanitize, repair
// and validate from repair/, solids from core/solids/).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/edits.h"
#include "core/pipeline.h"
#include "raster/simplify_stage.h"

namespace citymorph {

struct ConvertJob {
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;  // by extension: footprints (.geojson .shp .gpkg), solids (.step .igs), meshes
  bool force = false;                // write solids and meshes even when validation errors remain
  // The manual edits: in memory (an editing session's); unset: those of --edits FILE, when it is given.
  std::optional<std::vector<Edit>> edits;
  // An editing session's: the raster clusters simplified before, reused (one cache per set of parameters).
  std::shared_ptr<raster::ClusterCache> clusters;
};

// `citymorph convert`: read, sanitize, suppress, simplify (--simplify raster or dp; none: no stage), repair
// (--repair snap; none: no stage), validate; when a solid or mesh is asked for, solids; then one write stage per
// output, in the order given. With no output at all the pipeline stops after validate (a dry run for the tests);
// the tool asks for at least one. With edits (core/edits.h): their parameters set first, the edits stage after
// sanitize, the as-drawn stage after simplify.
Pipeline convert_pipeline(const Params& params, const ConvertJob& job);

// The edits of a job: its own, else the --edits file's (throws InputError naming it), else none.
std::vector<Edit> job_edits(const Params& params, const ConvertJob& job);

// `citymorph validate`: footprints are read (heights optional) and validated (1xx-3xx); STEP and IGES files are
// read back with OpenCASCADE, each solid checked (4xx) and the solids' floors checked as a partition (3xx). Throws
// ParamError for a mix of the two kinds.
Pipeline validate_pipeline(const Params& params, const std::vector<std::string>& inputs);

// `citymorph info`: the inputs read (heights optional) and every footprint's problems listed, nothing repaired.
Pipeline info_pipeline(const Params& params, const std::vector<std::string>& inputs);

}  // namespace citymorph
