# The rooms' layering, checked by the build: a library's sources may include only headers of the folders it may
# use. Each library declares them beside its link list:
#   citymorph_may_include(core raster)      # in raster/CMakeLists.txt
# A source of the folder (not its sub-folders, which are libraries of their own) that includes a header of another
# folder stops the configuration, naming the file, the include and the folders it may use.
# The same check runs as a script, for a test: cmake -DDIR=<folder> -DROOT=<source root> -DMAY=core,raster -P ...

if(CMAKE_SCRIPT_MODE_FILE)
  cmake_minimum_required(VERSION 3.22)  # the policies of the build (IN_LIST) in script mode too
endif()

function(citymorph_check_includes dir root may)
  file(GLOB sources "${dir}/*.h" "${dir}/*.cpp" "${dir}/*.in")
  set(bad "")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" header "${line}")
      get_filename_component(folder "${header}" DIRECTORY)
      if(folder STREQUAL "")
        continue()  # a header beside the source, or a generated one
      endif()
      if(NOT folder IN_LIST may)
        file(RELATIVE_PATH name "${root}" "${source}")
        string(APPEND bad "\n  ${name}: #include \"${header}\" (it may use: ${may})")
      endif()
    endforeach()
  endforeach()
  if(bad)
    message(FATAL_ERROR "an include crosses the rooms' layering:${bad}")
  endif()
endfunction()

# Called in a library's CMakeLists.txt: the folders its sources may include (its own is always allowed).
macro(citymorph_may_include)
  file(RELATIVE_PATH _citymorph_own "${CMAKE_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
  citymorph_check_includes("${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_SOURCE_DIR}" "${_citymorph_own};${ARGN}")
endmacro()

if(CMAKE_SCRIPT_MODE_FILE)
  string(REPLACE "," ";" MAY "${MAY}")  # MAY=core,raster: a list that survives a command line
  citymorph_check_includes("${DIR}" "${ROOT}" "${MAY}")
endif()
