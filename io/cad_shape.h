// A STEP or IGES file as OpenCASCADE reads it: the one place that sets up the reference reader (lengths in
// metres). Exposes OpenCASCADE types, so only code built against it includes this header.
#pragma once

#include <TopoDS_Shape.hxx>
#include <TopoDS_Solid.hxx>

#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::io {

// Throws std::runtime_error naming the file when it is missing or OpenCASCADE cannot read it.
TopoDS_Shape read_cad_shape(const std::string& path);

// One solid's own checks (4xx): BRepCheck_Analyzer, closed shells, two faces per edge, outward (positive volume).
// OpenCASCADE's readers heal what they can as they read (face orientation, vertex tolerances), so a solid read from a
// file rarely fails the first and last; the findings name the file and the solid's number.
struct SolidCheck {
  double volume = 0;  // m3, negative when the faces point inwards
  std::vector<Finding> findings;
};
SolidCheck check_solid(const TopoDS_Solid& solid, const std::string& path, std::size_t number);

}  // namespace citymorph::io
