# The stereodock library: one static library per module folder (stereodock_<module>), each
# linking the modules and packages its files include, PUBLIC where its headers include them.
# A module links only modules declared above it, so this order is the layering; the build
# fails when a module includes a module it does not link (cmake/StereodockModules.cmake,
# docs/architecture.md, whose module graph is generated from these declarations).
include(${PROJECT_SOURCE_DIR}/cmake/StereodockModules.cmake)
set(STEREODOCK_MODULE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

stereodock_module(common
  PRIVATE hwy::hwy)
stereodock_module(params)
stereodock_module(geometry
  PUBLIC Eigen3::Eigen)
stereodock_module(marker
  PUBLIC stereodock_geometry)
stereodock_module(vision
  PUBLIC stereodock_geometry stereodock_marker stereodock_params opencv_core
  PRIVATE stereodock_common opencv_imgproc opencv_calib3d hwy::hwy)
stereodock_module(optim
  PUBLIC stereodock_params
  PRIVATE stereodock_common)
stereodock_module(estimation
  PUBLIC stereodock_common stereodock_geometry stereodock_marker stereodock_optim stereodock_params stereodock_vision
         opencv_core
  PRIVATE Eigen3::Eigen opencv_imgproc opencv_calib3d OpenMP::OpenMP_CXX hwy::hwy)
# The fitness kernel's float steps must round as its scalar reference on every SIMD target:
# no multiply-add contracted into an FMA (GCC's C++ default is -ffp-contract=fast; docs/simd.md).
set_source_files_properties(estimation/fitness_section.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
stereodock_module(control
  PUBLIC stereodock_geometry stereodock_params)
stereodock_module(docking
  PUBLIC stereodock_control stereodock_params)
stereodock_module(pipeline
  PUBLIC stereodock_control stereodock_docking stereodock_estimation stereodock_geometry stereodock_params
         opencv_core)
stereodock_module(world
  PUBLIC stereodock_geometry stereodock_marker)
stereodock_module(render
  PUBLIC stereodock_common stereodock_geometry stereodock_marker stereodock_world opencv_core
  PRIVATE hwy::hwy)
# The renderer's Highway kernels round as their scalar references (no FMA contraction).
set_source_files_properties(render/upsample_kernel.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_source_files_properties(render/box_kernel.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# io: the file formats as plain codecs (calibration, marker, images, poses, strict YAML and
# the field tables' codec, stereo sources); the scenario's own reader is sim's.
stereodock_module(io
  PUBLIC stereodock_common stereodock_estimation stereodock_geometry stereodock_marker stereodock_params
         opencv_core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE opencv_imgcodecs opencv_videoio Threads::Threads)
stereodock_module(sim
  PUBLIC stereodock_control stereodock_docking stereodock_estimation stereodock_geometry stereodock_io
         stereodock_marker stereodock_params stereodock_pipeline stereodock_render stereodock_world
         Eigen3::Eigen
  PRIVATE stereodock_common stereodock_optim stereodock_vision yaml-cpp)
stereodock_module(runtime
  PUBLIC stereodock_io stereodock_pipeline)
stereodock_module(report
  PUBLIC stereodock_docking stereodock_estimation stereodock_geometry stereodock_io stereodock_marker
         stereodock_pipeline stereodock_render stereodock_sim stereodock_world opencv_core
         nlohmann_json::nlohmann_json
  PRIVATE stereodock_common stereodock_optim Eigen3::Eigen opencv_imgproc)

get_property(STEREODOCK_MODULE_NAMES GLOBAL PROPERTY STEREODOCK_MODULES)
foreach(m IN LISTS STEREODOCK_MODULE_NAMES)
  get_target_property(type stereodock_${m} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    target_link_libraries(stereodock_${m} PRIVATE stereodock_warnings)
  endif()
endforeach()

# Every module, with the packages apps/, tests/, bench/ and fuzz/ use directly.
add_library(stereodock INTERFACE)
foreach(m IN LISTS STEREODOCK_MODULE_NAMES)
  target_link_libraries(stereodock INTERFACE stereodock_${m})
endforeach()
target_link_libraries(stereodock INTERFACE
  Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Threads::Threads)
# The source tree's path as a generated header (stereodock_source_dir.h), not a -D on every
# command line, so that only the files that include it differ between two checkouts and a
# compiler cache (ccache with base_dir) serves the rest.
configure_file(${PROJECT_SOURCE_DIR}/cmake/stereodock_source_dir.h.in
  ${PROJECT_BINARY_DIR}/generated/stereodock_source_dir.h @ONLY)
target_include_directories(stereodock INTERFACE ${PROJECT_BINARY_DIR}/generated)

# Every module library as one build target (an INTERFACE library is none), for
# scripts/compare-render.sh.
add_custom_target(stereodock_libraries)
foreach(m IN LISTS STEREODOCK_MODULE_NAMES)
  get_target_property(type stereodock_${m} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    add_dependencies(stereodock_libraries stereodock_${m})
  endif()
endforeach()

# Links each module library whole into an empty program, so that a module whose code needs
# a library it does not link (a module or a package) fails to link, which the programs of
# apps/ and tests/, linking every module, cannot show:
# `cmake --build build/release --target stereodock_module_link_check`.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/link_check_main.cc CONTENT "int main() { return 0; }\n")
add_custom_target(stereodock_module_link_check)
foreach(m IN LISTS STEREODOCK_MODULE_NAMES)
  get_target_property(type stereodock_${m} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    add_executable(stereodock_${m}_link_check EXCLUDE_FROM_ALL ${CMAKE_CURRENT_BINARY_DIR}/link_check_main.cc)
    target_link_libraries(stereodock_${m}_link_check PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,stereodock_${m}>")
    add_dependencies(stereodock_module_link_check stereodock_${m}_link_check)
  endif()
endforeach()

# Rewrites the module graph of docs/architecture.md from these declarations (the test
# layering.doc fails while it differs).
add_custom_target(stereodock_module_graph_doc
  COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.cmake
          -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md -DMODE=write
          -P ${PROJECT_SOURCE_DIR}/cmake/module_graph_doc.cmake
  COMMENT "Writing the module graph into docs/architecture.md"
  VERBATIM)
