add_library(citymorph_core
  fault_injection.cpp
  finding_codes.cpp
  flow_domain.cpp
  geometry_stats.cpp
  params.cpp
  pipeline.cpp
  progress.cpp
  report.cpp
  suppress_stage.cpp
  douglas_peucker.cpp
  roof_estimate.cpp
  terrain.cpp
  wind_rose.cpp
  edits.cpp
  edit_stage.cpp
  box_pairs.cpp
  number_text.cpp
)
target_include_directories(citymorph_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(citymorph_core PUBLIC CGAL::CGAL citymorph_flags)
citymorph_may_include()

add_subdirectory(solids)
