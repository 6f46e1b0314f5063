# The modules of stereodock/ as CMake targets, and the build-time check that holds their
# layering (docs/architecture.md). stereodock_module() makes one library per module folder
# from the links it is given (other modules, external packages) and a check, run before the
# module compiles, that fails the build when a file of the module includes a module the
# module does not link. The declared links are the one source of truth: at the end of the
# configure step they are read back from the targets into module_graph.cmake in the build
# tree, which the check (cmake/check_layering.cmake) and the docs' module graph
# (cmake/module_graph_doc.cmake) read.
#
# A module may link only modules declared before it, so the order of the declarations is the
# layering and they cannot form a cycle (a cycle made later by hand with
# target_link_libraries is caught by the check).
#
# Usage (stereodock/CMakeLists.txt; the test fixture in tests/layering/fixture/ too):
#   set(STEREODOCK_MODULE_ROOT <folder holding the module folders>)   # default: current source dir
#   stereodock_module(<name> [PUBLIC <link>...] [PRIVATE <link>...])
# <name> is the folder <root>/<name>; the target is stereodock_<name>; its files include
# each other as "stereodock/<name>/file.h" from the parent of <root>. PUBLIC links are those
# the module's headers include, PRIVATE those only its sources include.

set(STEREODOCK_MODULES_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})

function(stereodock_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC;PRIVATE")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "stereodock_module(${name}): unexpected arguments ${arg_UNPARSED_ARGUMENTS} "
                        "(links go after PUBLIC or PRIVATE)")
  endif()
  if(NOT STEREODOCK_MODULE_ROOT)
    set(STEREODOCK_MODULE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  set(dir ${STEREODOCK_MODULE_ROOT}/${name})
  set(target stereodock_${name})
  if(NOT IS_DIRECTORY ${dir})
    message(FATAL_ERROR "stereodock_module(${name}): no folder ${dir}")
  endif()
  get_property(declared GLOBAL PROPERTY STEREODOCK_MODULES)
  foreach(link IN LISTS arg_PUBLIC arg_PRIVATE)
    if(link MATCHES "^stereodock_(.+)$" AND IS_DIRECTORY ${STEREODOCK_MODULE_ROOT}/${CMAKE_MATCH_1}
       AND NOT CMAKE_MATCH_1 IN_LIST declared)
      message(FATAL_ERROR "stereodock_module(${name}) links ${link}, which is not declared before it: "
                          "modules are declared in layering order, a module after everything it links")
    endif()
  endforeach()

  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cc)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${dir}/*.h)
  get_filename_component(include_root ${STEREODOCK_MODULE_ROOT} DIRECTORY)
  if(sources)
    add_library(${target} STATIC ${sources} ${headers})
    target_include_directories(${target} PUBLIC ${include_root})
    target_link_libraries(${target} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  else()
    if(arg_PRIVATE)
      message(FATAL_ERROR "stereodock_module(${name}) has only headers, so it cannot link "
                          "anything PRIVATE (${arg_PRIVATE})")
    endif()
    add_library(${target} INTERFACE ${headers})
    target_include_directories(${target} INTERFACE ${include_root})
    target_link_libraries(${target} INTERFACE ${arg_PUBLIC})
  endif()
  set_property(GLOBAL APPEND PROPERTY STEREODOCK_MODULES ${name})

  # The check runs again whenever a file of the module or a declaration changes; the
  # module's compilation waits for it.
  set(graph ${PROJECT_BINARY_DIR}/module_graph.cmake)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layering/${name}.stamp)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DGRAPH=${graph} -DROOT=${STEREODOCK_MODULE_ROOT} -DMODULES=${name}
            -DSTAMP=${stamp} -P ${STEREODOCK_MODULES_CMAKE_DIR}/check_layering.cmake
    DEPENDS ${sources} ${headers} ${graph} ${STEREODOCK_MODULES_CMAKE_DIR}/check_layering.cmake
    COMMENT "Checking the includes of module ${name} against its declared links"
    VERBATIM)
  add_custom_target(${target}_layering ALL DEPENDS ${stamp})
  add_dependencies(${target} ${target}_layering)

  get_property(deferred GLOBAL PROPERTY STEREODOCK_MODULE_GRAPH_DEFERRED)
  if(NOT deferred)
    set_property(GLOBAL PROPERTY STEREODOCK_MODULE_GRAPH_DEFERRED ON)
    set_property(GLOBAL PROPERTY STEREODOCK_MODULE_ROOT ${STEREODOCK_MODULE_ROOT})
    set_property(GLOBAL PROPERTY STEREODOCK_MODULE_GRAPH ${graph})
    set_property(GLOBAL PROPERTY STEREODOCK_MODULE_DECLARATIONS ${CMAKE_CURRENT_LIST_FILE})
    # At the end of the top-level CMakeLists.txt, so that links added anywhere count.
    cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _stereodock_write_module_graph)
  endif()
endfunction()

# Writes module_graph.cmake (in the build tree's top) from the module targets' links (rewritten
# only when it changes, so that the checks do not rerun for nothing):
#   STEREODOCK_MODULE_DECLARATIONS       the CMakeLists.txt that declares the modules
#   STEREODOCK_MODULES                   the modules in declaration order
#   STEREODOCK_MODULE_LINKS_<m>          the modules <m> links (PUBLIC and PRIVATE)
#   STEREODOCK_MODULE_PUBLIC_LINKS_<m>   those of them it links PUBLIC
#   STEREODOCK_MODULE_PACKAGES_<m>       its other links (external packages), as written
# Also refuses a folder of the module root that holds sources but is no module.
function(_stereodock_write_module_graph)
  get_property(modules GLOBAL PROPERTY STEREODOCK_MODULES)
  get_property(root GLOBAL PROPERTY STEREODOCK_MODULE_ROOT)
  get_property(declarations GLOBAL PROPERTY STEREODOCK_MODULE_DECLARATIONS)
  file(GLOB entries LIST_DIRECTORIES true RELATIVE ${root} ${root}/*)
  foreach(entry IN LISTS entries)
    if(IS_DIRECTORY ${root}/${entry})
      file(GLOB_RECURSE files ${root}/${entry}/*.h ${root}/${entry}/*.cc)
      if(files AND NOT entry IN_LIST modules)
        message(FATAL_ERROR "${root}/${entry}/ holds sources but is no module: declare it with "
                            "stereodock_module(${entry} ...)")
      endif()
    elseif(entry MATCHES "\\.(h|cc)$")
      message(FATAL_ERROR "${root}/${entry} is outside every module folder")
    endif()
  endforeach()

  set(text "# Generated at configure time by cmake/StereodockModules.cmake from the links of the\n")
  string(APPEND text "# module targets (stereodock_module() and any target_link_libraries). Do not edit.\n")
  string(APPEND text "set(STEREODOCK_MODULE_DECLARATIONS \"${declarations}\")\n")
  string(APPEND text "set(STEREODOCK_MODULES \"${modules}\")\n")
  foreach(m IN LISTS modules)
    get_target_property(type stereodock_${m} TYPE)
    set(all "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(all stereodock_${m} LINK_LIBRARIES)
    endif()
    get_target_property(interface stereodock_${m} INTERFACE_LINK_LIBRARIES)
    set(links "")
    set(public "")
    set(packages "")
    foreach(link IN LISTS all interface)
      if(link MATCHES "^\\$<LINK_ONLY:(.*)>$")  # a PRIVATE link of a static library
        set(link ${CMAKE_MATCH_1})
      endif()
      if(link MATCHES "^stereodock_(.+)$" AND CMAKE_MATCH_1 IN_LIST modules)
        list(APPEND links ${CMAKE_MATCH_1})
      elseif(NOT link MATCHES "^stereodock_" AND NOT link MATCHES "-NOTFOUND$")
        list(APPEND packages ${link})
      endif()
    endforeach()
    foreach(link IN LISTS interface)
      if(link MATCHES "^stereodock_(.+)$" AND CMAKE_MATCH_1 IN_LIST modules)
        list(APPEND public ${CMAKE_MATCH_1})
      endif()
    endforeach()
    list(REMOVE_DUPLICATES links)
    list(REMOVE_DUPLICATES public)
    list(REMOVE_DUPLICATES packages)
    string(APPEND text "set(STEREODOCK_MODULE_LINKS_${m} \"${links}\")\n")
    string(APPEND text "set(STEREODOCK_MODULE_PUBLIC_LINKS_${m} \"${public}\")\n")
    string(APPEND text "set(STEREODOCK_MODULE_PACKAGES_${m} \"${packages}\")\n")
  endforeach()
  get_property(graph GLOBAL PROPERTY STEREODOCK_MODULE_GRAPH)
  set(old "")
  if(EXISTS ${graph})
    file(READ ${graph} old)
  endif()
  if(NOT old STREQUAL text)
    file(WRITE ${graph} "${text}")
  endif()
endfunction()
