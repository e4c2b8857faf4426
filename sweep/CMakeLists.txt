# Sensor-noise sweeps (`galio sweep`): specs, their runs, executors, results and the report.
file(GLOB GALIO_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(galio_sweep ${GALIO_SWEEP_SOURCES})
target_include_directories(galio_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(galio_sweep PUBLIC galio_closed_loop galio_report yaml-cpp
  PRIVATE galio_warnings)
