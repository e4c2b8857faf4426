# The `galio` command line.
file(GLOB GALIO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(galio ${GALIO_APP_SOURCES})
target_link_libraries(galio PRIVATE galio_sim galio_report CLI11::CLI11 galio_warnings)
