# The `stereodock` command line.
file(GLOB STEREODOCK_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(stereodock_cli ${STEREODOCK_APP_SOURCES})
set_target_properties(stereodock_cli PROPERTIES OUTPUT_NAME stereodock
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(stereodock_cli PRIVATE stereodock stereodock_warnings)
if(TARGET CLI11::CLI11)
  target_link_libraries(stereodock_cli PRIVATE CLI11::CLI11)
endif()
# The revision `stereodock report` writes into docs/results.md (taken at configure time).
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
                  OUTPUT_VARIABLE STEREODOCK_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _git_rc)
  if(_git_rc EQUAL 0 AND STEREODOCK_GIT_REVISION)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cmd_report.cc PROPERTIES
      COMPILE_DEFINITIONS "STEREODOCK_GIT_REVISION=\"${STEREODOCK_GIT_REVISION}\"")
  endif()
endif()
