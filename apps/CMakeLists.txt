# The `stereodock` command line.
file(GLOB STEREODOCK_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(stereodock_cli ${STEREODOCK_APP_SOURCES})
set_target_properties(stereodock_cli PROPERTIES OUTPUT_NAME stereodock
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(stereodock_cli PRIVATE stereodock stereodock_warnings)
if(TARGET CLI11::CLI11)
  target_link_libraries(stereodock_cli PRIVATE CLI11::CLI11)
endif()
# The revision `stereodock report` writes into its documents, taken at every build (a
# revision taken at configure time goes stale as soon as a commit is made).
find_package(Git QUIET)
set(STEREODOCK_REVISION_CC ${CMAKE_CURRENT_BINARY_DIR}/generated/revision.cc)
add_custom_target(stereodock_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${STEREODOCK_REVISION_CC}
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/write_revision.cmake
  BYPRODUCTS ${STEREODOCK_REVISION_CC}
  COMMENT "source revision")
target_sources(stereodock_cli PRIVATE ${STEREODOCK_REVISION_CC})
add_dependencies(stereodock_cli stereodock_revision)
