// A STEP or IGES file as OpenCASCADE reads it: the one place that sets up the reference reader (lengths in
// metres). Exposes OpenCASCADE types, so only code built against it includes this header.
#pragma once

#include <TopoDS_Shape.hxx>

#include <string>

namespace citymorph::io {

// Throws std::runtime_error naming the file when it is missing or OpenCASCADE cannot read it.
TopoDS_Shape read_cad_shape(const std::string& path);

}  // namespace citymorph::io
