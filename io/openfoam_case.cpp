#include "io/openfoam_case.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/cad_writers.h"
#include "io/frame.h"

namespace citymorph::io {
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
     << ") simpleGrading (1 1 1)\n);\n\nedges\n(\n);\n\nboundary\n(\n"
        "    inlet  { type patch; faces ((0 4 7 3)); }\n"
        "    outlet { type patch; faces ((1 2 6 5)); }\n"
        "    sides  { type patch; faces ((0 1 5 4) (3 7 6 2)); }\n"
        "    top    { type patch; faces ((4 5 6 7)); }\n"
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
     << "    refinementBox\n    {\n        type searchableBox;\n        min  " << vec(b[0], b[1], b[2])
     << ";\n        max  " << vec(b[3], b[4], b[5]) << ";\n    }\n}\n\n"
     << "castellatedMeshControls\n{\n"
     << "    maxLocalCells       10000000;\n    maxGlobalCells      200000000;\n    minRefinementCells  0;\n"
     << "    maxLoadUnbalance    0.10;\n    nCellsBetweenLevels 3;\n"
     << "    features\n    (\n        { file \"buildings.eMesh\"; level " << m.wall_level << "; }\n    );\n"
     << "    refinementSurfaces\n    {\n        buildings\n        {\n            level (" << m.wall_level << " "
     << m.wall_level << ");\n            patchInfo { type wall; }\n        }\n"
     << (terrain ? "        ground\n        {\n            level (" + std::to_string(box_level) + " " +
                       std::to_string(box_level) + ");\n            patchInfo { type wall; }\n        }\n"
                 : std::string())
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

std::string feature_extract() {
  return dictionary("dictionary", "surfaceFeatureExtractDict",
                    "buildings.stl\n{\n    extractionMethod extractFromSurface;\n    includedAngle    150;\n"
                    "    subsetFeatures\n    {\n        nonManifoldEdges no;\n        openEdges        yes;\n    }\n"
                    "    writeObj         no;\n}\n",
                    "system");
}

std::string control(const Params& p) {
  const long end = std::lround(p.iterations);
  return dictionary("dictionary", "controlDict",
                    "application     simpleFoam;\nstartFrom       latestTime;\nstartTime       0;\nstopAt          endTime;\n"
                    "endTime         " + std::to_string(end) + ";\ndeltaT          1;\nwriteControl    timeStep;\n"
                    "writeInterval   " + std::to_string(std::max(1L, end / 5)) + ";\npurgeWrite      0;\n"
                    "writeFormat     ascii;\nwritePrecision  8;\nwriteCompression off;\ntimeFormat      general;\n"
                    "timePrecision   6;\nrunTimeModifiable true;\nlibs (\"libatmosphericModels.so\");\n",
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
  double ground = 0;  // the inlet's ground elevation: the profile's z = 0 (the terrain's boundary height)
};

Abl abl(const Params& p, double ground) {
  Abl a{p.wind_speed, p.reference_height, p.roughness, 0, 0, 0, ground};
  a.u_star = kKarman * a.u_ref / std::log((a.z_ref + a.z0) / a.z0);
  a.k = a.u_star * a.u_star / std::sqrt(kCmu);
  a.epsilon_ref = std::pow(a.u_star, 3) / (kKarman * (a.z_ref + a.z0));
  return a;
}

std::string abl_entries(const Abl& a) {
  return "        flowDir         (1 0 0);\n        zDir            (0 0 1);\n        Uref            " + num(a.u_ref) +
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

void write_fields(const fs::path& dir, const Params& p, double ground) {
  const Abl a = abl(p, ground);
  const std::string k = num(a.k), eps = num(a.epsilon_ref), slip = entries({{"type", "slip"}});
  const std::string walls = "\"buildings.*\"";
  write_file(dir / "0/U", field("volVectorField", "U", "[0 1 -1 0 0 0 0]", "(0 0 0)",
                                {{"inlet", "        type            atmBoundaryLayerInletVelocity;\n" + abl_entries(a)},
                                 {"outlet", entries({{"type", "inletOutlet"}, {"inletValue", "uniform (0 0 0)"},
                                                     {"value", "uniform (0 0 0)"}})},
                                 {"ground", entries({{"type", "noSlip"}})},
                                 {walls, entries({{"type", "noSlip"}})},
                                 {"sides", slip},
                                 {"top", slip}}));
  write_file(dir / "0/p", field("volScalarField", "p", "[0 2 -2 0 0 0 0]", "0",
                                {{"inlet", entries({{"type", "zeroGradient"}})},
                                 {"outlet", entries({{"type", "fixedValue"}, {"value", "uniform 0"}})},
                                 {"ground", entries({{"type", "zeroGradient"}})},
                                 {walls, entries({{"type", "zeroGradient"}})},
                                 {"sides", slip},
                                 {"top", slip}}));
  write_file(dir / "0/k", field("volScalarField", "k", "[0 2 -2 0 0 0 0]", k,
                                {{"inlet", "        type            atmBoundaryLayerInletK;\n" + abl_entries(a)},
                                 {"outlet", entries({{"type", "inletOutlet"}, {"inletValue", "uniform " + k},
                                                     {"value", "uniform " + k}})},
                                 {"ground", entries({{"type", "kqRWallFunction"}, {"value", "uniform " + k}})},
                                 {walls, entries({{"type", "kqRWallFunction"}, {"value", "uniform " + k}})},
                                 {"sides", slip},
                                 {"top", slip}}));
  write_file(dir / "0/epsilon", field("volScalarField", "epsilon", "[0 2 -3 0 0 0 0]", eps,
                                      {{"inlet", "        type            atmBoundaryLayerInletEpsilon;\n" +
                                                     abl_entries(a)},
                                       {"outlet", entries({{"type", "inletOutlet"}, {"inletValue", "uniform " + eps},
                                                           {"value", "uniform " + eps}})},
                                       {"ground", entries({{"type", "epsilonWallFunction"}, {"value", "uniform " + eps}})},
                                       {walls, entries({{"type", "epsilonWallFunction"}, {"value", "uniform " + eps}})},
                                       {"sides", slip},
                                       {"top", slip}}));
  write_file(dir / "0/nut", field("volScalarField", "nut", "[0 2 -1 0 0 0 0]", "0",
                                  {{"inlet", entries({{"type", "calculated"}, {"value", "uniform 0"}})},
                                   {"outlet", entries({{"type", "calculated"}, {"value", "uniform 0"}})},
                                   {"ground", entries({{"type", "nutkAtmRoughWallFunction"}, {"z0", "uniform " + num(a.z0)},
                                                       {"value", "uniform 0"}})},
                                   {walls, entries({{"type", "nutkWallFunction"}, {"value", "uniform 0"}})},
                                   {"sides", entries({{"type", "calculated"}, {"value", "uniform 0"}})},
                                   {"top", entries({{"type", "calculated"}, {"value", "uniform 0"}})}}));
}

const char* kAllrun = R"(#!/bin/sh
# Meshes the case written by citymorph (OpenFOAM v1912): blockMesh, surfaceFeatureExtract, snappyHexMesh, checkMesh.
# Then run the flow with: simpleFoam > log.simpleFoam
cd "${0%/*}" || exit 1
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
  write_file(dir / "system/surfaceFeatureExtractDict", feature_extract());
  write_file(dir / "system/controlDict", control(params));
  write_file(dir / "system/fvSchemes", schemes());
  write_file(dir / "system/fvSolution", solution());
  write_file(dir / "constant/transportProperties",
             dictionary("dictionary", "transportProperties", "transportModel  Newtonian;\n\nnu              1.5e-05;\n",
                        "constant"));
  write_file(dir / "constant/turbulenceProperties",
             dictionary("dictionary", "turbulenceProperties",
                        "simulationType RAS;\n\nRAS\n{\n    RASModel        kEpsilon;\n    turbulence      on;\n"
                        "    printCoeffs     on;\n}\n",
                        "constant"));
  write_fields(dir, params, model.terrain ? model.terrain->boundary_z : 0.0);
  write_file(dir / "Allrun", kAllrun);
  fs::permissions(dir / "Allrun", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  fs::create_directories(dir / "constant/triSurface");
  const WindFrame frame = d.frame;
  const VertexMap to_wind = [frame](const std::array<double, 3>& v) {
    const Point w = frame.to_wind(Point(v[0], v[1]));
    return std::array<double, 3>{w.x(), w.y(), v[2]};
  };
  write_stl(model, plan, (dir / "constant/triSurface/buildings.stl").string(), to_wind);
  // The terrain reaches two background cells past the domain's sides, so that it cuts every cell along them.
  if (model.terrain) write_terrain_stl(model, (dir / "constant/triSurface/terrain.stl").string(), 2 * d.mesh.cell, to_wind);
}

}  // namespace citymorph::io
