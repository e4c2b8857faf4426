# Map reuse: the saved multi-session map on disk (and, built on it, relocalisation in a map and
# the merging of sessions).
file(GLOB GALIO_MAPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(galio_maps ${GALIO_MAPS_SOURCES})
target_include_directories(galio_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(galio_maps PUBLIC galio_estimator galio_drivers yaml-cpp
  PRIVATE galio_warnings)
