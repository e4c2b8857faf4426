find_package(GTest REQUIRED)
include(GoogleTest)
# PCL is an oracle for a few tests only; its headers stay out of everything else.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
set(GALIO_PCL_TESTS pcd_io_test map_io_test vlp16_pcl_oracle_test vlp16_pcl_oracle_rates_test
  vlp16_simulate_pcap_test)

# Every test gets exactly one CTest label, so that `ctest -L unit` is the quick suite:
#   integration  the executable runs the galio binary (tests/cli_runner.h, GALIO_BINARY) or a
#                whole simulated drive (RunSimulation). Read from the source, so a new such
#                test cannot be missed (CI configures afresh; locally, re-run cmake after adding
#                one of these to an existing file).
#   closed_loop  the estimate steers the simulated vehicle (the simulator drives on what the
#                estimator outputs): list the executable in GALIO_CLOSED_LOOP_TESTS.
#   slow         a test case that would be `unit` but takes over 5 s in a full `ctest -j2` run
#                on the 2-core machine: listed by name in GALIO_SLOW_TESTS. Over 10 s would
#                have left 159 s of unit tests (80 s of wall time at -j2) on a busy machine;
#                over 5 s leaves 73 s, and `ctest -L unit -j2` takes 11 s on a quiet one.
#   unit         everything else: the default.
set(GALIO_CLOSED_LOOP_TESTS closed_loop_test)
# Measured in a full `ctest -j2 --timeout 300` of the tree before issue 15, on the 2-core
# machine while other builds ran: about three times what the same cases take on a quiet one.
set(GALIO_SLOW_TESTS
  GpsPoseGraph.ARecoveryStepIsNotBelieved  # 19 s
  GpsPoseGraph.AlignsRejectsAJumpAndBeatsOdometryAndRawFixes  # 9 s
  GpsPoseGraph.LoopClosuresMakeTheTwoPassesAgree  # 22 s
  GpsPoseGraph.ReLevellingKeepsTheStartHeight  # 6 s
  GpsPoseGraph.VelocitiesHoldTheDistanceWhereTheOdometrySlips  # 30 s
  GpsReceiverTest.OpenSkyCepIsTwoAndAHalfMetres  # 10 s
  GpsReceiverTest.StreetCanyonBlocksAndReflects  # 6 s
  ImuModelTest.AllanVarianceAtLongTauShowsTheRandomWalk  # 9 s
  ImuModelTest.BiasRandomWalkGrowsAtTheConfiguredRate  # 13 s
  LoopCloser.AGuessFarFromTheTruthGivesNoLoop  # 7 s
  LoopCloser.TiesTheReturnPassToTheFirstOneToCentimetres  # 5 s
  MapBuilder.CarvingRemovesAMovingCarAndKeepsTheStreet  # 6 s
  MapBuilder.KeyframesKeepTheStreetAndStillCarveTheCar  # 7 s
  MapBuilder.ThreadsDoNotChangeTheMap  # 8 s
  StaticStreet.MapFollowsThePosesItIsBuiltWith  # 16 s
  StaticStreet.MapLiesOnTheSurfacesAtTheVoxelDensity  # 11 s
  Renderer.TopViewShowsSceneAndOverlayWhereMappingSays  # 11 s
  RouteProximity.AgreesWithDistanceToRoute  # 8 s
  ScanToMap.RegistersAStreetScanAgainstALargeMap  # 11 s
  SlidingWindowTest.MarginalisedShortWindowMatchesTheFullBatch  # 32 s
  VehicleSim.DrivesBlockScene  # 5 s
  VehicleSim.LongRouteStaysOnTrack  # 17 s
)

# One test executable per *_test.cc; each test case is registered with CTest.
file(GLOB GALIO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
set(GALIO_TEST_TARGETS)
foreach(src ${GALIO_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE
    galio_sweep galio_closed_loop galio_maps galio_sim galio_report GTest::gmock GTest::gtest_main galio_warnings)
  target_compile_definitions(${name} PRIVATE
    GALIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GALIO_BINARY="$<TARGET_FILE:galio>")
  if(name IN_LIST GALIO_PCL_TESTS)
    target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${PCL_LIBRARIES})
  endif()
  file(READ ${src} test_source)
  if(name IN_LIST GALIO_CLOSED_LOOP_TESTS)
    set(label closed_loop)
  elseif(test_source MATCHES "tests/cli_runner\\.h|GALIO_BINARY|RunSimulation\\(")
    set(label integration)
  else()
    set(label unit)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  string(APPEND GALIO_TARGET_LABELS "set(galio_label_${name} ${label})\n")
  list(APPEND GALIO_TEST_TARGETS ${name})
endforeach()

# The labels are set once CTest has discovered the cases, by a script read after every
# executable's discovery script (TEST_INCLUDE_FILES are read in order): a case gets `slow` or
# its executable's label, never both (CTest appends LABELS set twice). A slow case's name that
# no executable has any more is a warning, so the list does not rot.
set(GALIO_LABEL_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/galio_slow_labels.cmake)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/slow_labels.cmake.in ${GALIO_LABEL_SCRIPT} @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${GALIO_LABEL_SCRIPT})

# The closed-loop scenario suite (scenarios/*.yaml): each scenario a test of its own, passing
# when `galio drive` meets the scenario's criteria (exit 0; 3 when it misses one). One
# ray-casting thread each, so that `ctest -j2` runs two of them on the two cores.
file(GLOB GALIO_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(scenario ${GALIO_SCENARIOS})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME scenario.${name}
    COMMAND galio drive ${scenario} --out ${CMAKE_CURRENT_BINARY_DIR}/scenario_runs/${name}
      --overwrite --quiet --threads 1)
  set_tests_properties(scenario.${name} PROPERTIES LABELS closed_loop)
endforeach()
