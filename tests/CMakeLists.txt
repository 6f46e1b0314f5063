# GoogleTest suite: unit tests mirroring stereodock/, plus CLI tests.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE STEREODOCK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(stereodock_tests ${STEREODOCK_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test_util.cc)
target_link_libraries(stereodock_tests PRIVATE stereodock stereodock_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(stereodock_tests PRIVATE
  STEREODOCK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  STEREODOCK_CLI_PATH="$<TARGET_FILE:stereodock_cli>")
if(STEREODOCK_SANITIZE)
  # Statistical tests run at a fifth of their size under the sanitizers (5-10x slower);
  # the Release run checks the full-size figures.
  target_compile_definitions(stereodock_tests PRIVATE STEREODOCK_TEST_SANITIZED=1)
endif()
add_dependencies(stereodock_tests stereodock_cli)
gtest_discover_tests(stereodock_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The repository stands alone: no tracked file refers to files outside it (the independent
# validation set at ../shared/validation excepted: a data input; scripts/check-standalone.sh).
add_test(NAME RepositoryStandsAlone
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-standalone.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(RepositoryStandsAlone PROPERTIES TIMEOUT 60)
