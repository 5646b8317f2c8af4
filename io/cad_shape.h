// A STEP or IGES file as OpenCASCADE reads it: the one place that sets up the reference reader (lengths in
// metres). Exposes OpenCASCADE types, so only code built against it includes this header.
#pragma once

#include <TopoDS_Shape.hxx>
#include <TopoDS_Solid.hxx>

#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::io {

// Throws std::runtime_error naming the file when it is missing or OpenCASCADE cannot read it. STEP without healing.
TopoDS_Shape read_cad_shape(const std::string& path);

// One solid's own checks (4xx): BRepCheck_Analyzer, closed shells, two faces per edge, outward (positive volume),
// no vertex or edge with a tolerance over 1 mm. STEP is read without OpenCASCADE's shape healing; its IGES reader
// heals what it can as it reads (face orientation), so an IGES solid rarely fails the first and the outward check.
// The findings name the file and the solid's number.
struct SolidCheck {
  double volume = 0;  // m3, negative when the faces point inwards
  std::vector<Finding> findings;
};
SolidCheck check_solid(const TopoDS_Solid& solid, const std::string& path, std::size_t number);

}  // namespace citymorph::io
