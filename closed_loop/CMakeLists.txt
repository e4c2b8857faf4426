# The closed loop: the simulator and the estimator in one process, the car steering on galio's
# output (closed_loop_run.h). The glue between sim/ and the run pipeline; neither knows it.
file(GLOB GALIO_CLOSED_LOOP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(galio_closed_loop ${GALIO_CLOSED_LOOP_SOURCES})
target_include_directories(galio_closed_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(galio_closed_loop PUBLIC galio_sim galio_pipeline galio_evaluation galio_report
  PRIVATE galio_warnings)
