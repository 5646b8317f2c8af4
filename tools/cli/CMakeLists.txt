# What only the `citymorph` tool needs: its command line (flags from the parameter table, the usage text and the
# reference in Markdown) and the input summary of `citymorph info`.
add_library(citymorph_cli
  command_line.cpp
  reference.cpp
  summary.cpp
)
target_link_libraries(citymorph_cli PUBLIC citymorph_core)
citymorph_may_include(core)
