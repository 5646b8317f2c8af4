# The simplification stage: the paper's raster morphology on label images (OpenCV).
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)

add_library(citymorph_raster
  arc_shape.cpp
  labels.cpp
  merge.cpp
  polygonize.cpp
  simplify_cluster.cpp
  simplify_stage.cpp
)
target_include_directories(citymorph_raster SYSTEM PUBLIC ${OPENCV_INCLUDE_DIR})
target_link_libraries(citymorph_raster PUBLIC citymorph_core ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY})
citymorph_may_include(core)
