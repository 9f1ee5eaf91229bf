# SPDX-License-Identifier: MIT
# API reference: `cmake --build <build> --target docs` runs Doxygen (Debian's `doxygen`) on every
# header under include/lesdem (detail/ folders and namespaces excluded), with warnings as
# errors, into <build>/docs/api/html: a public type, member or parameter without its `///`
# comment fails the build. `docs-coverage` runs the same without failing and leaves the list
# in <build>/docs/coverage/warnings.log. Not part of the default build; .ci/run builds `docs`
# when doxygen is installed.
find_program(LESDEM_DOXYGEN doxygen)

if(NOT LESDEM_DOXYGEN)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo "lesdem docs: doxygen not found (apt-get install -y doxygen), API reference not built"
    COMMAND ${CMAKE_COMMAND} -E false)
  return()
endif()

# lesdem_docs_target(NAME OUT_DIR WARN_AS_ERROR headers...)
function(lesdem_docs_target name out warn_as_error)
  set(LESDEM_DOCS_OUT ${out})
  set(LESDEM_DOCS_WARN_AS_ERROR ${warn_as_error})
  set(LESDEM_DOCS_PREDEFINED "LESDEM_HAS_FFTW3=1 LESDEM_HAS_OPENMP=1")
  set(LESDEM_DOCS_INPUT "")
  foreach(h IN LISTS ARGN)
    string(APPEND LESDEM_DOCS_INPUT " \"${h}\"")
  endforeach()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile.in ${out}/Doxyfile @ONLY)
  add_custom_target(${name}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${LESDEM_DOXYGEN} ${out}/Doxyfile
    WORKING_DIRECTORY ${out}
    COMMENT "Doxygen: ${name} -> ${out}/html"
    VERBATIM)
endfunction()

# Every public header; internals under detail/ folders are not API (detail namespaces are
# excluded by EXCLUDE_SYMBOLS in Doxyfile.in).
file(GLOB_RECURSE _all CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/lesdem/*.hpp)
list(FILTER _all EXCLUDE REGEX "/detail/")
lesdem_docs_target(docs ${CMAKE_CURRENT_BINARY_DIR}/api FAIL_ON_WARNINGS ${_all})
lesdem_docs_target(docs-coverage ${CMAKE_CURRENT_BINARY_DIR}/coverage NO ${_all})
add_custom_command(TARGET docs-coverage POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E echo "undocumented public API: see ${CMAKE_CURRENT_BINARY_DIR}/coverage/warnings.log"
  VERBATIM)
