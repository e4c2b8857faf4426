# Real-device input: UDP, serial, pcap and log files, decoded into the estimator's plain structs.
file(GLOB_RECURSE GALIO_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(GALIO_DRIVERS_SOURCES)
  add_library(galio_drivers ${GALIO_DRIVERS_SOURCES})
else()
  add_library(galio_drivers INTERFACE)
endif()
