# The map editor of `citymorph edit`: the editing session (edits, undo, runs, exports) and its HTTP server on
# 127.0.0.1 (Debian's cpp-httplib), serving the HTML report's page in its editing mode.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(citymorph_edit
  edit_session.cpp
  edit_server.cpp
)
# Public: the tests drive the server with the same library's client.
target_link_libraries(citymorph_edit PUBLIC citymorph_pipeline PkgConfig::HTTPLIB)
citymorph_may_include(core raster io tools/pipeline)
