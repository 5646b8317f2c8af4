# What the test programs share: paths to the datasets and the tool, scratch folders, seeds, small shapes, reading
# files back, and the checks a pipeline's result must pass.
add_library(citymorph_test_support files.cpp)
target_include_directories(citymorph_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(citymorph_test_support PUBLIC citymorph_core)
