# Google Benchmark executable `stereodock_bench` (docs/benchmarks.md).
find_package(benchmark REQUIRED)
file(GLOB STEREODOCK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(stereodock_bench ${STEREODOCK_BENCH_SOURCES})
set_target_properties(stereodock_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(stereodock_bench PRIVATE stereodock stereodock_warnings benchmark::benchmark)
target_compile_definitions(stereodock_bench PRIVATE STEREODOCK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# Renders a fixed set of stereo pairs, to compare two builds of the renderer
# (scripts/compare-render.sh) and to count its instructions (docs/rendering.md).
add_executable(stereodock_render_check ${CMAKE_CURRENT_SOURCE_DIR}/render_check/render_check.cc)
set_target_properties(stereodock_render_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(stereodock_render_check PRIVATE stereodock stereodock_warnings)

