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

# The layering (docs/architecture.md): the build's include check fails on a fixture that
# breaks it and passes on the library; each module library links whole with only what it
# declares (stereodock/CMakeLists.txt); the doc's module graph is the declared one.
add_test(NAME layering.fixture
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_CURRENT_BINARY_DIR}/layering_fixture
          -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/run_fixture.cmake)
add_test(NAME layering.modules
  COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.cmake
          -DROOT=${PROJECT_SOURCE_DIR}/stereodock -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering.links
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target stereodock_module_link_check)
add_test(NAME layering.doc
  COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.cmake
          -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md -DMODE=check
          -P ${PROJECT_SOURCE_DIR}/cmake/module_graph_doc.cmake)
set_tests_properties(layering.fixture layering.modules layering.links layering.doc PROPERTIES TIMEOUT 300)

# The repository stands alone: no tracked file refers to files outside it (the independent
# validation set at ../shared/validation excepted: a data input; scripts/check-standalone.sh).
add_test(NAME RepositoryStandsAlone
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-standalone.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(RepositoryStandsAlone PROPERTIES TIMEOUT 60)

# Campaigns (docs/campaigns.md): a 4-cell sweep as 3 shards through a single-node Slurm the
# test starts on loopback (munged, slurmctld, slurmd; skipped with the reason, after running
# the campaign through GNU parallel, where Slurm cannot start), and through GNU parallel; the
# merged files must be byte-identical to one process's. Seconds each.
add_test(NAME campaign.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign/campaign_test.sh $<TARGET_FILE:stereodock_cli> ${PROJECT_SOURCE_DIR})
add_test(NAME campaign.parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign/campaign_test.sh $<TARGET_FILE:stereodock_cli> ${PROJECT_SOURCE_DIR} parallel)
set_tests_properties(campaign.slurm campaign.parallel PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
