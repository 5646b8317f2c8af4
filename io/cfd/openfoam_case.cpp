#include "io/cfd/openfoam_case.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/wind_rose.h"
#include "io/cad_writers.h"
#include "io/frame.h"

namespace citymorph::cfd {

using io::VertexMap;
using io::frame_notes;
using io::lower_extension;
using io::write_stl;
using io::write_terrain_stl;

namespace {

namespace fs = std::filesystem;

constexpr double kKarman = 0.41;  // von Karman's constant, as OpenFOAM's atmBoundaryLayer takes it
constexpr double kCmu = 0.09;

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string vec(double x, double y, double z) {
  std::ostringstream os;
  os.precision(10);
  os << '(' << x << ' ' << y << ' ' << z << ')';
  return os.str();
}

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

void write_executable(const fs::path& path, const std::string& text) {
  write_file(path, text);
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

// An OpenFOAM dictionary file: the FoamFile header, then the body.
std::string dictionary(const std::string& cls, const std::string& object, const std::string& body,
                       const std::string& location = "") {
  std::string s = "/* written by citymorph for OpenFOAM v1912 */\nFoamFile\n{\n    version     2.0;\n    format      ascii;\n"
                  "    class       " + cls + ";\n";
  if (!location.empty()) s += "    location    \"" + location + "\";\n";
  return s + "    object      " + object + ";\n}\n\n" + body;
}

// `notes`: the case's frame (frame_notes), as comments before the vertices.
std::string block_mesh(const Domain& d, const std::vector<std::string>& notes) {
  const auto& n = d.mesh.cells;
  std::ostringstream os;
  os << "scale 1;\n\n// the flow domain; its\n";
  for (const std::string& note : notes) os << "// " << note << "\n";
  os << "vertices\n(\n";
  for (double z : {d.z0, d.z1})
    for (auto [x, y] : {std::pair{d.x0, d.y0}, {d.x1, d.y0}, {d.x1, d.y1}, {d.x0, d.y1}})
      os << "    " << vec(x, y, z) << "\n";
  os << ");\n\nblocks\n(\n    hex (0 1 2 3 4 5 6 7) (" << n[0] << " " << n[1] << " " << n[2]
     << ") simpleGrading (1 1 1)\n);\n\nedges\n(\n);\n\nboundary\n(\n";
  if (d.rose)  // the box's sides lie outside the round domain: snappyHexMesh removes their cells
    os << "    outside { type patch; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2)); }\n";
  else
    os << "    inlet  { type patch; faces ((0 4 7 3)); }\n"
          "    outlet { type patch; faces ((1 2 6 5)); }\n"
          "    sides  { type patch; faces ((0 1 5 4) (3 7 6 2)); }\n";
  os << "    top    { type patch; faces ((4 5 6 7)); }\n"
        "    ground { type wall;  faces ((0 3 2 1)); }\n"
        ");\n\nmergePatchPairs\n(\n);\n";
  return dictionary("dictionary", "blockMeshDict", os.str(), "system");
}

// With `terrain`, the ground is the surface terrain.stl (patch ground), refined one level coarser than the walls.
std::string snappy(const Domain& d, bool terrain) {
  const MeshSizes& m = d.mesh;
  const auto& b = m.refinement_box;
  const int box_level = std::max(0, m.wall_level - 1);
  std::ostringstream os;
  os << "castellatedMesh true;\nsnap            true;\naddLayers       false;\n\n"
     << "geometry\n{\n    buildings.stl\n    {\n        type triSurfaceMesh;\n        name buildings;\n    }\n"
     << (terrain ? "    terrain.stl\n    {\n        type triSurfaceMesh;\n        name ground;\n    }\n" : "")
     << (d.rose ? "    sector.stl\n    {\n        type triSurfaceMesh;\n        name sector;\n    }\n" : "")
     << "    refinementBox\n    {\n        type searchableBox;\n        min  " << vec(b[0], b[1], b[2])
     << ";\n        max  " << vec(b[3], b[4], b[5]) << ";\n    }\n}\n\n"
     << "castellatedMeshControls\n{\n"
     << "    maxLocalCells       10000000;\n    maxGlobalCells      200000000;\n    minRefinementCells  0;\n"
     << "    maxLoadUnbalance    0.10;\n    nCellsBetweenLevels 3;\n"
     << "    features\n    (\n        { file \"buildings.eMesh\"; level " << m.wall_level << "; }\n"
     << (d.rose ? "        { file \"sector.eMesh\"; level 0; }\n" : "") << "    );\n"
     << "    refinementSurfaces\n    {\n        buildings\n        {\n            level (" << m.wall_level << " "
     << m.wall_level << ");\n            patchInfo { type wall; }\n        }\n"
     << (terrain ? "        ground\n        {\n            level (" + std::to_string(box_level) + " " +
                       std::to_string(box_level) + ");\n            patchInfo { type wall; }\n        }\n"
                 : std::string())
     // The round domain's lateral boundary, one patch per sector (its regions 00, 01, ...: sector_00, ...).
     << (d.rose ? "        sector\n        {\n            level (0 0);\n            patchInfo { type patch; }\n        }\n"
                : "")
     << "    }\n"
     << "    resolveFeatureAngle 30;\n"
     << "    refinementRegions\n    {\n        refinementBox\n        {\n            mode inside;\n"
     << "            levels ((1e15 " << box_level << "));\n        }\n    }\n"
     << "    // in the air: the top layer of background cells, at fractions of a cell no refinement puts on a face\n"
     << "    locationInMesh " << vec(m.location_in_mesh[0], m.location_in_mesh[1], m.location_in_mesh[2]) << ";\n"
     << "    allowFreeStandingZoneFaces true;\n}\n\n"
     << "snapControls\n{\n    nSmoothPatch    3;\n    tolerance       2.0;\n    nSolveIter      100;\n"
     << "    nRelaxIter      5;\n    nFeatureSnapIter 10;\n    implicitFeatureSnap    false;\n"
     << "    explicitFeatureSnap    true;\n    multiRegionFeatureSnap false;\n}\n\n"
     << "addLayersControls\n{\n    relativeSizes       true;\n    layers\n    {\n    }\n    expansionRatio      1.2;\n"
     << "    finalLayerThickness 0.5;\n    minThickness        0.1;\n    nGrow               0;\n"
     << "    featureAngle        60;\n    slipFeatureAngle    30;\n    nRelaxIter          3;\n"
     << "    nSmoothSurfaceNormals 1;\n    nSmoothNormals      3;\n    nSmoothThickness    10;\n"
     << "    maxFaceThicknessRatio 0.5;\n    maxThicknessToMedialRatio 0.3;\n    minMedialAxisAngle  90;\n"
     << "    nBufferCellsNoExtrude 0;\n    nLayerIter          50;\n}\n\n"
     << "meshQualityControls\n{\n    #include \"meshQualityDict\"\n}\n\nmergeTolerance 1e-6;\n";
  return dictionary("dictionary", "snappyHexMeshDict", os.str(), "system");
}

// The limits snappyHexMesh keeps while snapping: checkMesh's own (skewness 4 on every face, non-orthogonality 70), so
// that the mesh it leaves passes checkMesh.
std::string mesh_quality() {
  return dictionary("dictionary", "meshQualityDict",
                    "maxNonOrtho 65;\nmaxBoundarySkewness 4;\nmaxInternalSkewness 4;\nmaxConcave 80;\nminVol 1e-13;\n"
                    "minTetQuality 1e-15;\nminArea -1;\nminTwist 0.02;\nminDeterminant 0.001;\nminFaceWeight 0.05;\n"
                    "minVolRatio 0.01;\nminTriangleTwist -1;\nnSmoothScale 4;\nerrorReduction 0.75;\n"
                    "relaxed\n{\n    maxNonOrtho 70;\n}\n",
                    "system");
}

// The features snapped to: the buildings' edges, and with a round domain its sectors' vertical edges and rims.
std::string feature_extract(bool rose) {
  auto surface = [](const std::string& stl) {
    return stl + "\n{\n    extractionMethod extractFromSurface;\n    includedAngle    150;\n"
                 "    subsetFeatures\n    {\n        nonManifoldEdges no;\n        openEdges        yes;\n    }\n"
                 "    writeObj         no;\n}\n";
  };
  return dictionary("dictionary", "surfaceFeatureExtractDict",
                    surface("buildings.stl") + (rose ? "\n" + surface("sector.stl") : std::string()), "system");
}

std::string control(const Params& p, const std::string& functions = "") {
  const long end = std::lround(p.iterations);
  return dictionary("dictionary", "controlDict",
                    "application     simpleFoam;\nstartFrom       latestTime;\nstartTime       0;\nstopAt          endTime;\n"
                    "endTime         " + std::to_string(end) + ";\ndeltaT          1;\nwriteControl    timeStep;\n"
                    "writeInterval   " + std::to_string(std::max(1L, end / 5)) + ";\npurgeWrite      0;\n"
                    "writeFormat     ascii;\nwritePrecision  8;\nwriteCompression off;\ntimeFormat      general;\n"
                    "timePrecision   6;\nrunTimeModifiable true;\nlibs (\"libatmosphericModels.so\");\n" + functions,
                    "system");
}

std::string schemes() {
  return dictionary("dictionary", "fvSchemes",
                    "ddtSchemes\n{\n    default steadyState;\n}\n\ngradSchemes\n{\n    default Gauss linear;\n"
                    "    grad(U) cellLimited Gauss linear 1;\n    grad(k) cellLimited Gauss linear 1;\n"
                    "    grad(epsilon) cellLimited Gauss linear 1;\n}\n\ndivSchemes\n{\n    default none;\n"
                    "    div(phi,U) bounded Gauss linearUpwind grad(U);\n"
                    "    div(phi,k) bounded Gauss upwind;\n    div(phi,epsilon) bounded Gauss upwind;\n"
                    "    div((nuEff*dev2(T(grad(U))))) Gauss linear;\n}\n\nlaplacianSchemes\n{\n"
                    "    default Gauss linear limited corrected 0.5;\n}\n\ninterpolationSchemes\n{\n    default linear;\n}\n\n"
                    "snGradSchemes\n{\n    default limited corrected 0.5;\n}\n\nwallDist\n{\n    method meshWave;\n}\n",
                    "system");
}

std::string solution() {
  return dictionary("dictionary", "fvSolution",
                    "solvers\n{\n    p\n    {\n        solver GAMG;\n        smoother GaussSeidel;\n"
                    "        tolerance 1e-6;\n        relTol 0.1;\n    }\n\n    \"(U|k|epsilon)\"\n    {\n"
                    "        solver smoothSolver;\n        smoother symGaussSeidel;\n        tolerance 1e-6;\n"
                    "        relTol 0.1;\n    }\n}\n\nSIMPLE\n{\n    nNonOrthogonalCorrectors 1;\n    consistent yes;\n"
                    "    residualControl\n    {\n        p 1e-4;\n        U 1e-4;\n        \"(k|epsilon)\" 1e-4;\n    }\n}\n\n"
                    "relaxationFactors\n{\n    equations\n    {\n        U 0.9;\n        \"(k|epsilon)\" 0.7;\n    }\n"
                    "    fields\n    {\n        p 0.5;\n    }\n}\n",
                    "system");
}

// The atmospheric boundary layer of the inlet (Richards and Hoxey): friction velocity from the reference wind speed.
// The inlet conditions compute their profiles from these entries (a `value` entry would override them).
struct Abl {
  double u_ref, z_ref, z0, u_star, k, epsilon_ref;
  double ground = 0;             // the inlet's ground elevation: the profile's z = 0 (the terrain's boundary height)
  double flow_x = 1, flow_y = 0;  // the flow direction in the case's frame
};

Abl abl(const Params& p, double ground, double flow_x, double flow_y) {
  Abl a{p.wind_speed, p.reference_height, p.roughness, 0, 0, 0, ground, flow_x, flow_y};
  a.u_star = kKarman * a.u_ref / std::log((a.z_ref + a.z0) / a.z0);
  a.k = a.u_star * a.u_star / std::sqrt(kCmu);
  a.epsilon_ref = std::pow(a.u_star, 3) / (kKarman * (a.z_ref + a.z0));
  return a;
}

std::string abl_entries(const Abl& a) {
  return "        flowDir         " + vec(a.flow_x, a.flow_y, 0) + ";\n        zDir            (0 0 1);\n        Uref            " + num(a.u_ref) +
         ";\n        Zref            " + num(a.z_ref) + ";\n        z0              uniform " + num(a.z0) +
         ";\n        zGround         uniform " + num(a.ground) + ";\n        kappa           " + num(kKarman) + ";\n        Cmu             " +
         num(kCmu) + ";\n";
}

// One field: its class, dimensions, internal value, and the condition of each patch group.
std::string field(const std::string& cls, const std::string& name, const std::string& dims, const std::string& internal,
                  const std::vector<std::pair<std::string, std::string>>& patches) {
  std::string body = "dimensions      " + dims + ";\n\ninternalField   uniform " + internal + ";\n\nboundaryField\n{\n";
  for (const auto& [patch, condition] : patches) body += "    " + patch + "\n    {\n" + condition + "    }\n";
  return dictionary(cls, name, body + "}\n", "0");
}

std::string entries(std::initializer_list<std::pair<const char*, std::string>> kv) {
  std::string s;
  for (const auto& [k, v] : kv) s += "        " + std::string(k) + std::string(16 - std::string(k).size(), ' ') + v + ";\n";
  return s;
}

// What a patch is to the flow: where it enters, leaves, a rough ground, the buildings' walls, or a slip boundary.
enum class Role { inlet, outlet, ground, walls, slip };
using Patches = std::vector<std::pair<std::string, Role>>;

// A box case's patches, in the order its fields list them.
Patches box_patches() {
  return {{"inlet", Role::inlet}, {"outlet", Role::outlet}, {"ground", Role::ground},
          {"\"buildings.*\"", Role::walls}, {"sides", Role::slip}, {"top", Role::slip}};
}

// Each field's condition for each role.
void write_fields(const fs::path& dir, const Abl& a, const Patches& patches) {
  const std::string k = num(a.k), eps = num(a.epsilon_ref), slip = entries({{"type", "slip"}});
  auto list = [&](auto condition) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [name, role] : patches) out.emplace_back(name, condition(role));
    return out;
  };
  write_file(dir / "0/U", field("volVectorField", "U", "[0 1 -1 0 0 0 0]", "(0 0 0)", list([&](Role r) {
    switch (r) {
      case Role::inlet: return "        type            atmBoundaryLayerInletVelocity;\n" + abl_entries(a);
      case Role::outlet: return entries({{"type", "inletOutlet"}, {"inletValue", "uniform (0 0 0)"}, {"value", "uniform (0 0 0)"}});
      case Role::ground: case Role::walls: return entries({{"type", "noSlip"}});
      default: return slip;
    }
  })));
  write_file(dir / "0/p", field("volScalarField", "p", "[0 2 -2 0 0 0 0]", "0", list([&](Role r) {
    if (r == Role::outlet) return entries({{"type", "fixedValue"}, {"value", "uniform 0"}});
    return r == Role::slip ? slip : entries({{"type", "zeroGradient"}});
  })));
  write_file(dir / "0/k", field("volScalarField", "k", "[0 2 -2 0 0 0 0]", k, list([&](Role r) {
    switch (r) {
      case Role::inlet: return "        type            atmBoundaryLayerInletK;\n" + abl_entries(a);
      case Role::outlet: return entries({{"type", "inletOutlet"}, {"inletValue", "uniform " + k}, {"value", "uniform " + k}});
      case Role::ground: case Role::walls: return entries({{"type", "kqRWallFunction"}, {"value", "uniform " + k}});
      default: return slip;
    }
  })));
  write_file(dir / "0/epsilon", field("volScalarField", "epsilon", "[0 2 -3 0 0 0 0]", eps, list([&](Role r) {
    switch (r) {
      case Role::inlet: return "        type            atmBoundaryLayerInletEpsilon;\n" + abl_entries(a);
      case Role::outlet:
        return entries({{"type", "inletOutlet"}, {"inletValue", "uniform " + eps}, {"value", "uniform " + eps}});
      case Role::ground: case Role::walls: return entries({{"type", "epsilonWallFunction"}, {"value", "uniform " + eps}});
      default: return slip;
    }
  })));
  write_file(dir / "0/nut", field("volScalarField", "nut", "[0 2 -1 0 0 0 0]", "0", list([&](Role r) {
    if (r == Role::ground)
      return entries({{"type", "nutkAtmRoughWallFunction"}, {"z0", "uniform " + num(a.z0)}, {"value", "uniform 0"}});
    if (r == Role::walls) return entries({{"type", "nutkWallFunction"}, {"value", "uniform 0"}});
    return entries({{"type", "calculated"}, {"value", "uniform 0"}});
  })));
}

// The fluid's properties: air, k-epsilon.
void write_constant(const fs::path& dir) {
  write_file(dir / "constant/transportProperties",
             dictionary("dictionary", "transportProperties", "transportModel  Newtonian;\n\nnu              1.5e-05;\n",
                        "constant"));
  write_file(dir / "constant/turbulenceProperties",
             dictionary("dictionary", "turbulenceProperties",
                        "simulationType RAS;\n\nRAS\n{\n    RASModel        kEpsilon;\n    turbulence      on;\n"
                        "    printCoeffs     on;\n}\n",
                        "constant"));
}

// The meshing steps every Allrun runs, each with its log, and checkMesh's verdict.
constexpr const char* kMeshSteps = R"(cd "${0%/*}" || exit 1
# OpenFOAM's binaries need only WM_PROJECT_DIR (Debian's openfoam package); keep a value already set.
WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
export WM_PROJECT_DIR
for step in blockMesh surfaceFeatureExtract "snappyHexMesh -overwrite" checkMesh; do
    name="${step%% *}"
    echo "running $step"
    $step > "log.$name" 2>&1 || { echo "$name failed: see log.$name"; exit 1; }
done
if grep -q "Mesh OK" log.checkMesh; then echo "checkMesh: Mesh OK"; else echo "checkMesh failed: see log.checkMesh"; exit 1; fi
)";

const std::string kAllrun = std::string(R"(#!/bin/sh
# Meshes the case written by citymorph (OpenFOAM v1912): blockMesh, surfaceFeatureExtract, snappyHexMesh, checkMesh.
# Then run the flow with: simpleFoam > log.simpleFoam
)") + kMeshSteps;

const std::string kAllrunRose = std::string(R"(#!/bin/sh
# The wind-rose study written by citymorph (OpenFOAM v1912): meshes once (blockMesh, surfaceFeatureExtract,
# snappyHexMesh, checkMesh), then runs simpleFoam for every wind direction, each a case wind_DEG sharing the mesh.
# ./Allrun 0 90 runs only those; ./Allrun.direction DEG runs one on the mesh already made.
)") + kMeshSteps + "for deg in ${*:-DIRECTIONS}; do ./Allrun.direction \"$deg\" || exit 1; done\n";

const char* kAllrunDirection = R"sh(#!/bin/sh
# One wind direction of the study on the shared mesh: ./Allrun.direction DEG (after ./Allrun has meshed).
cd "${0%/*}" || exit 1
WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
export WM_PROJECT_DIR
[ -d "wind_$1" ] || { echo "no case wind_$1: the study's directions are $(ls -d wind_* | sed 's/wind_//' | tr '\n' ' ')"; exit 1; }
[ -f constant/polyMesh/owner ] || { echo "no mesh yet: run ./Allrun first"; exit 1; }
echo "running simpleFoam for the wind from $1 degrees"
(cd "wind_$1" && simpleFoam > log.simpleFoam 2>&1) || { echo "simpleFoam failed: see wind_$1/log.simpleFoam"; exit 1; }
)sh";

// The round domain's lateral boundary as an ASCII STL, one solid per sector (00, 01, ...), reaching a cell below the
// ground and above the top so that only its sides cut the background mesh.
std::string sector_stl(const Domain& d) {
  const Rose& r = *d.rose;
  const std::vector<Point> corners = r.corners();
  const double lo = d.z0 - d.mesh.cell, hi = d.z1 + d.mesh.cell;
  std::ostringstream os;
  os.precision(17);
  const std::size_t n = corners.size();
  for (int k = 0; k < r.sectors; ++k) {
    const std::string name = sector_name(k).substr(7);
    os << "solid " << name << "\n";
    for (std::size_t m = n; m-- > 0;) {  // the sector's sides, clockwise
      if (side_sector(m, r.sectors, r.facets) != k) continue;
      const Point& a = corners[m];
      const Point& b = corners[(m + 1) % n];
      const double ax = CGAL::to_double(a.x()), ay = CGAL::to_double(a.y());
      const double bx = CGAL::to_double(b.x()), by = CGAL::to_double(b.y());
      const double len = std::hypot(by - ay, ax - bx);
      const double nx = (by - ay) / len, ny = (ax - bx) / len;  // outward
      for (const auto& tri : {std::array<std::array<double, 3>, 3>{{{ax, ay, lo}, {bx, by, lo}, {bx, by, hi}}},
                              std::array<std::array<double, 3>, 3>{{{ax, ay, lo}, {bx, by, hi}, {ax, ay, hi}}}}) {
        os << "facet normal " << nx << ' ' << ny << " 0\n outer loop\n";
        for (const auto& v : tri) os << "  vertex " << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
        os << " endloop\nendfacet\n";
      }
    }
    os << "endsolid " << name << "\n";
  }
  return os.str();
}

// The flux through each sector patch, summed, in the log and in postProcessing/: the sign shows inflow (negative).
std::string sector_flux_functions(const Rose& r) {
  std::string s = "\nfunctions\n{\n";
  for (int k = 0; k < r.sectors; ++k)
    s += "    flux_" + sector_name(k) + "\n    {\n        type            surfaceFieldValue;\n"
         "        libs            (\"libfieldFunctionObjects.so\");\n        writeControl    timeStep;\n"
         "        writeInterval   1;\n        log             true;\n        writeFields     false;\n"
         "        regionType      patch;\n        name            " + sector_name(k) + ";\n"
         "        operation       sum;\n        fields          (phi);\n    }\n";
  return s + "}\n";
}

// One direction's case: its own 0/ (the upwind sectors inlets, the others outlets), its system/, and the mesh
// shared by a link to the study's constant/polyMesh.
void write_direction_case(const fs::path& root, const Domain& d, const RoseDirection& r, const Params& params) {
  const fs::path dir = root / ("wind_" + num(r.direction));
  const WindFrame flow(r.direction);
  Patches patches;
  for (int k = 0; k < d.rose->sectors; ++k)
    patches.emplace_back(sector_name(k),
                         std::find(r.inlets.begin(), r.inlets.end(), k) != r.inlets.end() ? Role::inlet : Role::outlet);
  patches.insert(patches.end(), {{"outside", Role::slip}, {"ground", Role::ground}, {"\"buildings.*\"", Role::walls},
                                 {"top", Role::slip}});
  write_fields(dir, abl(params, 0.0, flow.ux, flow.uy), patches);
  write_file(dir / "system/controlDict", control(params, sector_flux_functions(*d.rose)));
  write_file(dir / "system/fvSchemes", schemes());
  write_file(dir / "system/fvSolution", solution());
  write_constant(dir);
  std::error_code ignored;
  fs::remove(dir / "constant/polyMesh", ignored);
  fs::create_directory_symlink("../../constant/polyMesh", dir / "constant/polyMesh");
  write_file(dir / ("wind_" + num(r.direction) + ".foam"), "");
}

}  // namespace

bool is_openfoam_case(const std::string& path) { return lower_extension(path) == ".foam"; }

std::string case_folder(const std::string& path) {
  fs::path p(path);
  return (p.parent_path() / p.stem()).string();
}

void write_openfoam_case(const CityModel& model, const std::vector<SolidUnit>& plan, const Params& params,
                         const std::string& path) {
  if (!model.domain) throw std::logic_error(path + ": no flow domain (the domain stage did not run)");
  const Domain& d = *model.domain;
  const fs::path dir = case_folder(path);
  const std::string name = fs::path(path).stem().string();
  write_file(dir / (name + ".foam"), "");
  write_file(dir / "system/blockMeshDict", block_mesh(d, frame_notes(model.frame, &d.frame)));
  write_file(dir / "system/snappyHexMeshDict", snappy(d, model.terrain.has_value()));
  write_file(dir / "system/meshQualityDict", mesh_quality());
  write_file(dir / "system/surfaceFeatureExtractDict", feature_extract(d.rose.has_value()));
  write_file(dir / "system/controlDict", control(params));
  write_file(dir / "system/fvSchemes", schemes());
  write_file(dir / "system/fvSolution", solution());
  write_constant(dir);
  if (d.rose) {  // a study: the mesh here, a case per direction beside it
    std::string directions;
    for (const RoseDirection& r : d.rose->directions) {
      write_direction_case(dir, d, r, params);
      if (!directions.empty()) directions += ' ';
      directions += num(r.direction);
    }
    std::string allrun = kAllrunRose;
    allrun.replace(allrun.find("DIRECTIONS"), 10, directions);
    write_executable(dir / "Allrun", allrun);
    write_executable(dir / "Allrun.direction", kAllrunDirection);
  } else {
    write_fields(dir, abl(params, model.terrain ? model.terrain->boundary_z : 0.0, 1, 0), box_patches());
    write_executable(dir / "Allrun", kAllrun);
  }
  fs::create_directories(dir / "constant/triSurface");
  const WindFrame frame = d.frame;
  const VertexMap to_wind = [frame](const std::array<double, 3>& v) {
    const Point w = frame.to_wind(Point(v[0], v[1]));
    return std::array<double, 3>{w.x(), w.y(), v[2]};
  };
  write_stl(model, plan, (dir / "constant/triSurface/buildings.stl").string(), to_wind);
  if (d.rose) write_file(dir / "constant/triSurface/sector.stl", sector_stl(d));
  // The terrain reaches two background cells past the domain's sides, so that it cuts every cell along them.
  if (model.terrain) write_terrain_stl(model, (dir / "constant/triSurface/terrain.stl").string(), 2 * d.mesh.cell, to_wind);
}

}  // namespace citymorph::cfd
