# The test layering.fixture: configures and builds the fixture project next to this file,
# whose modules break the layering on purpose, and fails unless each break fails the build
# with a message naming the file, the line, the include and what is missing, while the
# clean modules build.
#   cmake -DBUILD=<scratch dir> -DGENERATOR=<generator> -DMAKE_PROGRAM=<its program>
#         -DCXX=<compiler> -P run_fixture.cmake
cmake_minimum_required(VERSION 3.25)
set(fixture ${CMAKE_CURRENT_LIST_DIR}/fixture)
file(REMOVE_RECURSE ${BUILD})

function(configure expect_ok expect_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${fixture} -B ${BUILD} -G ${GENERATOR}
                          -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM} -DCMAKE_CXX_COMPILER=${CXX} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  check("configure ${ARGN}" ${expect_ok} "${expect_text}" ${rc} "${out}")
endfunction()

function(build target expect_ok expect_text)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} --target ${target}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  check("build ${target}" ${expect_ok} "${expect_text}" ${rc} "${out}")
endfunction()

function(check what expect_ok expect_text rc out)
  if(expect_ok AND NOT rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected to succeed, failed:\n${out}")
  endif()
  if(NOT expect_ok AND rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected to fail, succeeded:\n${out}")
  endif()
  string(FIND "${out}" "${expect_text}" at)
  if(at LESS 0)
    message(FATAL_ERROR "${what}: the output lacks\n  ${expect_text}\nit was:\n${out}")
  endif()
  message(STATUS "${what}: ${expect_text}")
endfunction()

configure(TRUE "Generating done")
# A module that links what it includes builds.
build(stereodock_side TRUE "libstereodock_side.a")
# A source including a module its module does not link: the library does not build.
build(stereodock_mid FALSE
  "stereodock/mid/mid.cc:3: error: #include \"stereodock/side/side.h\": module mid does not link module side (stereodock_mid links base: add stereodock_side to its links in CMakeLists.txt)")
# A header including a module linked only PRIVATE.
build(stereodock_top FALSE
  "stereodock/top/top.h:3: error: #include \"stereodock/base/base.h\": a header of module top includes module base, which stereodock_top links PRIVATE")
# An include pointing upward, to a module that depends on the includer.
build(stereodock_low FALSE
  "stereodock/low/low.h:3: error: #include \"stereodock/high/high.h\" points upward: module high depends on module low (high -> low)")
# A cycle in the declared links, made by a link added after the declarations.
configure(TRUE "Generating done" -DFIXTURE_CYCLE=ON)
build(stereodock_base FALSE "CMakeLists.txt: error: the declared module links form a cycle: base -> side -> base")
# A link none of the module's files includes (here the one that made the cycle).
build(stereodock_base FALSE "CMakeLists.txt: error: stereodock_base links module side, but no file of base includes it")
# A module linking a module declared after it is refused at configure time.
configure(FALSE "stereodock_module(low) links stereodock_high, which is not declared" -DFIXTURE_CYCLE=OFF -DFIXTURE_LATE=ON)
file(REMOVE_RECURSE ${BUILD})
