# libFuzzer targets for the io/ readers (docs/fuzzing.md). Configured by the top-level
# option STEREODOCK_BUILD_FUZZ, which also instruments the library (fuzzer-no-link, ASan,
# UBSan). Run them with scripts/run-fuzz.sh.
set(STEREODOCK_FUZZ_TARGETS fuzz_marker_yaml fuzz_calibration fuzz_scenario_yaml fuzz_image_pair)
foreach(t IN LISTS STEREODOCK_FUZZ_TARGETS)
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cc)
  target_link_libraries(${t} PRIVATE stereodock)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(stereodock_fuzz DEPENDS ${STEREODOCK_FUZZ_TARGETS})
