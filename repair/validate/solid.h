// The solids of a STEP or IGES file read back with OpenCASCADE, checked: each solid's own checks (4xx), its planar
// faces and floor for the checks between solids. Exposes OpenCASCADE types, so only code built against it includes
// this header.
#pragma once

// CGAL before OpenCASCADE: OpenCASCADE defines a macro `Handle` that CGAL's headers use as a name.
#include "core/city_model.h"
#include "core/report.h"

#include <TopoDS_Shape.hxx>
#include <TopoDS_Solid.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>

#include <optional>
#include <string>
#include <vector>

namespace citymorph::validate {

constexpr double kGap = 1e-3;    // metres: a solid's vertices and edges meet what they bound within this
constexpr double kOnFace = 1e-6;  // metres: a vertex this close to a face's plane, or to a corner, is on it

// A planar face of a solid read back: its plane with the outward normal, its rings projected along the axis
// nearest the normal (rings of fewer than three vertices left out), and its corners.
struct FlatFace {
  gp_Pnt origin;
  gp_Dir normal;
  int u = 0, v = 1;
  Ring outer;
  std::vector<Ring> holes;
  bool simple = false;  // every ring simple, the outer one there
  std::vector<gp_Pnt> corners;
};

struct SolidFaces {
  std::vector<gp_Pnt> vertices;
  std::vector<FlatFace> faces;
};

// One solid's own checks (4xx): BRepCheck_Analyzer, closed shells, two faces per edge, outward (positive volume),
// no vertex or edge with a tolerance over 1 mm. STEP is read without OpenCASCADE's shape healing; its IGES reader
// heals what it can as it reads (face orientation), so an IGES solid rarely fails the first and the outward check.
// The findings name the file and the solid's number.
struct SolidCheck {
  double volume = 0;  // m3, negative when the faces point inwards
  std::vector<Finding> findings;
};
SolidCheck check_solid(const TopoDS_Solid& solid, const std::string& path, std::size_t number);

SolidFaces faces_of(const TopoDS_Solid& solid);

// The lowest face of the solid whose outward normal points down, as a footprint (outer counter-clockwise).
std::optional<Building> floor_of(const SolidFaces& solid, int number);

// The vertices of `a` that lie in a face of `b` without being a corner of it: there the two solids do not meet
// face to face (a wall of one ends in the middle of the other's wall).
std::vector<gp_Pnt> vertices_inside_faces(const SolidFaces& a, const SolidFaces& b);

// What the check of one solid leaves for the file's check: its own findings and volume, its faces for the contacts.
struct SolidResult {
  SolidCheck check;
  SolidFaces faces;
};

// The solids of a shape, in its order; and one solid's checks and faces (its number names it in the findings).
std::vector<TopoDS_Solid> solids_of(const TopoDS_Shape& shape);
SolidResult check_of(const TopoDS_Solid& solid, const std::string& path, std::size_t number);

}  // namespace citymorph::validate
