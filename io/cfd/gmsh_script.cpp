#include "io/cfd/gmsh_script.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/wind_rose.h"
#include "io/cad_writers.h"

namespace citymorph::cfd {

using io::lower_extension;

std::string geo_path(const std::string& cad_path) {
  return std::filesystem::path(cad_path).replace_extension(".geo").string();
}

bool writes_geo(const std::string& cad_path, const std::vector<std::string>& outputs) {
  const std::string ext = lower_extension(cad_path);
  if (ext != ".igs" && ext != ".iges") return true;
  return std::none_of(outputs.begin(), outputs.end(), [&](const std::string& out) {
    const std::string e = lower_extension(out);
    return (e == ".step" || e == ".stp") && geo_path(out) == geo_path(cad_path);
  });
}

void write_fluid_geo(const std::string& cad_path, const Domain& d, bool with_buildings,
                     const std::vector<std::string>& notes, const std::vector<std::array<double, 6>>& ground_boxes) {
  std::ostringstream g;
  g.precision(12);
  const double e = 1e-3;  // metres: a boundary's plane found within this
  // "Surface In BoundingBox" takes the surfaces whose bounding box lies within the box given.
  auto box = [&](double x0, double y0, double z0, double x1, double y1, double z1) {
    std::ostringstream b;
    b.precision(12);
    b << "Surface In BoundingBox{" << x0 - e << ", " << y0 - e << ", " << z0 - e << ", " << x1 + e << ", " << y1 + e
      << ", " << z1 + e << "}";
    return b.str();
  };
  g << "// Written by citymorph: the fluid volume of " << std::filesystem::path(cad_path).filename().string()
    << " with its boundaries as physical groups (wind frame: x along the flow, z up, metres).\n"
    << "// Mesh it with: gmsh " << std::filesystem::path(geo_path(cad_path)).filename().string() << " -3\n";
  for (const std::string& note : notes) g << "// " << note << "\n";
  g << "SetFactory(\"OpenCASCADE\");\n"
    << "Geometry.OCCScaling = 0.001;  // OpenCASCADE reads STEP and IGES in millimetres: back to metres\n"
    << "v() = ShapeFromFile(\"" << std::filesystem::path(cad_path).filename().string() << "\");\n"
    << "fluid = v(#v() - 1);  // " << (with_buildings ? "the last volume: the buildings come first" : "the only volume")
    << "\n"
    ;
  // The lateral boundary: the box's inlet, outlet and sides, or a round domain's sectors, each facet in its own box.
  std::vector<std::string> sides{"inlet", "outlet", "sides"};
  if (d.rose) {
    sides.clear();
    const std::vector<Point> outline = d.rose->corners();
    const std::size_t n = outline.size();
    for (int k = 0; k < d.rose->sectors; ++k) g << sector_name(k) << "() = {};\n";
    for (std::size_t m = 0; m < n; ++m) {
      const double px = CGAL::to_double(outline[m].x()), py = CGAL::to_double(outline[m].y());
      const double qx = CGAL::to_double(outline[(m + 1) % n].x()), qy = CGAL::to_double(outline[(m + 1) % n].y());
      const int sector = side_sector(m, d.rose->sectors, d.rose->facets);
      g << sector_name(sector) << "() += " << box(std::min(px, qx), std::min(py, qy), d.z0, std::max(px, qx),
                                                  std::max(py, qy), d.z1) << ";\n";
    }
    for (int k = 0; k < d.rose->sectors; ++k) sides.push_back(sector_name(k));
  } else {
    g << "inlet() = " << box(d.x0, d.y0, d.z0, d.x0, d.y1, d.z1) << ";\n"
      << "outlet() = " << box(d.x1, d.y0, d.z0, d.x1, d.y1, d.z1) << ";\n"
      << "sides() = " << box(d.x0, d.y0, d.z0, d.x1, d.y0, d.z1) << ";\n"
      << "sides() += " << box(d.x0, d.y1, d.z0, d.x1, d.y1, d.z1) << ";\n";
  }
  g << "top() = " << box(d.x0, d.y0, d.z1, d.x1, d.y1, d.z1) << ";\n";
  if (ground_boxes.empty()) {
    g << "ground() = " << box(d.x0, d.y0, d.z0, d.x1, d.y1, d.z0) << ";\n";
  } else {  // the terrain's triangles, each in its own box: no wall or roof fits in one
    g << "ground() = {};\n";
    for (const auto& b : ground_boxes) g << "ground() += " << box(b[0], b[1], b[2], b[3], b[4], b[5]) << ";\n";
    g << "ground() = Unique(ground());  // a small triangle lies in its neighbours' boxes too\n";
  }
  std::string all, counts, formats;
  for (const std::string& side : sides) all += side + "(), ";
  g << "buildings() = Abs(Boundary{ Volume{fluid}; });\n"
    << "buildings() -= {" << all << "top(), ground()};\n"
    << "Physical Volume(\"fluid\") = {fluid};\n";
  for (const std::string& group : sides) {
    g << "Physical Surface(\"" << group << "\") = " << group << "();\n";
    formats += group + " %g ";
    counts += "#" + group + "(), ";
  }
  g << "Physical Surface(\"top\") = top();\n"
    << "Physical Surface(\"ground\") = ground();\n"
    << "Physical Surface(\"buildings\") = buildings();\n"
    << "Printf(\"citymorph physical groups: " << formats << "top %g ground %g buildings %g\", " << counts
    << "#top(), #ground(), #buildings());\n"
    << "// Cells: the background size of the domain, the wall size at the buildings.\n"
    << "Mesh.MeshSizeMax = " << d.mesh.cell << ";\n"
    << "Mesh.MeshSizeMin = " << d.mesh.wall_cell << ";\n"
    << "MeshSize{ PointsOf{ Surface{buildings()}; } } = " << d.mesh.wall_cell << ";\n";
  const std::string path = geo_path(cad_path);
  std::ofstream out(path);
  out << g.str();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace citymorph::cfd
