# libFuzzer targets: one executable per fuzz/*_fuzz.cc, each defining LLVMFuzzerTestOneInput.
# Built only when configured with -DGALIO_FUZZ=ON and clang; ci/fuzz.sh does that (with
# AddressSanitizer and coverage instrumentation of the libraries) and runs every target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GALIO_FUZZ=ON needs clang++ (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ or run ci/fuzz.sh")
endif()
file(GLOB GALIO_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
set(GALIO_FUZZ_TARGETS "")
foreach(src ${GALIO_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(${name} PRIVATE galio_drivers galio_warnings)
  if(name STREQUAL "map_keyframes_fuzz")
    target_link_libraries(${name} PRIVATE galio_maps)
  endif()
  list(APPEND GALIO_FUZZ_TARGETS ${name})
endforeach()
# `ninja galio_fuzz` builds every target.
add_custom_target(galio_fuzz DEPENDS ${GALIO_FUZZ_TARGETS})
