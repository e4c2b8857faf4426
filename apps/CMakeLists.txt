# The run pipeline (estimator, GPS pose graph, map and the files of a run), shared by the
# commands that feed it from a dataset or the devices and by the closed loop (closed_loop/).
set(GALIO_PIPELINE_SOURCES run_pipeline.cc status_table.cc map_ingest.cc gps_input.cc
  session_map_recorder.cc map_localization.cc run_pipeline_outputs.cc)
list(TRANSFORM GALIO_PIPELINE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(galio_pipeline ${GALIO_PIPELINE_SOURCES})
target_include_directories(galio_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(galio_pipeline PUBLIC galio_estimator galio_drivers galio_sensor_models galio_maps
  PRIVATE galio_warnings)

# The `galio` command line.
file(GLOB GALIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GALIO_APP_SOURCES ${GALIO_PIPELINE_SOURCES})
add_executable(galio ${GALIO_APP_SOURCES})
target_link_libraries(galio PRIVATE galio_sweep galio_closed_loop galio_pipeline galio_maps galio_sim galio_report
  CLI11::CLI11 galio_warnings)
# What `galio sweep` records as the version of the runs' binary.
find_package(Git QUIET)
set(GALIO_COMMIT "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE GALIO_COMMIT
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
target_compile_definitions(galio PRIVATE GALIO_VERSION="${PROJECT_VERSION} ${GALIO_COMMIT}")
