add_library(citymorph_repair
  check_footprints.cpp
)
target_link_libraries(citymorph_repair PUBLIC citymorph_core)
