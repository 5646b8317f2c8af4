// A STEP or IGES file as OpenCASCADE reads it: the one place that sets up the reference reader (lengths in
// metres). Exposes OpenCASCADE types, so only code built against it includes this header.
#pragma once

// CGAL before OpenCASCADE: OpenCASCADE defines a macro `Handle` that CGAL's headers use as a name.
#include "core/report.h"

#include <IFSelect_ReturnStatus.hxx>
#include <TopoDS_Shape.hxx>
#include <XSControl_Reader.hxx>
#include <TopoDS_Solid.hxx>

#include <memory>
#include <string>
#include <vector>

namespace citymorph::io {

// Throws std::runtime_error naming the file when it is missing or OpenCASCADE cannot read it. STEP without healing.
TopoDS_Shape read_cad_shape(const std::string& path);

// A reader set up the one way the project reads CAD files (IGES, or STEP without healing), and the shape it gives
// for what ReadFile returned; throws std::runtime_error naming the file when OpenCASCADE cannot read it.
std::unique_ptr<XSControl_Reader> make_reader(bool iges);
TopoDS_Shape transferred(XSControl_Reader& reader, IFSelect_ReturnStatus read, const std::string& path);

}  // namespace citymorph::io
