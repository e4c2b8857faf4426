find_package(GTest REQUIRED)
include(GoogleTest)
# PCL is an oracle for a few tests only; its headers stay out of everything else.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
set(GALIO_PCL_TESTS pcd_io_test map_io_test vlp16_pcl_oracle_test vlp16_simulate_pcap_test)
# One test executable per *_test.cc; each test case is registered with CTest.
file(GLOB GALIO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${GALIO_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE galio_sim galio_report GTest::gmock GTest::gtest_main galio_warnings)
  target_compile_definitions(${name} PRIVATE
    GALIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GALIO_BINARY="$<TARGET_FILE:galio>")
  if(name IN_LIST GALIO_PCL_TESTS)
    target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${PCL_LIBRARIES})
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endforeach()
