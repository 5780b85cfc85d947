cmake_policy(VERSION 3.18)
# Build-time check of the layering (cmake/layering.cmake). In lib/<layer>, every
# #include "<folder>/..." must name <layer> itself or a layer it depends on; a header under
# "<folder>/detail/" (a folder's internals) may be included only from lib/<folder> itself (the
# tools may include none); only lib/h5/hdf5.cpp includes HDF5.
# Run as cmake -DSOURCE_DIR=... -DTABLE=<layering_table.cmake> -P check_includes.cmake.
include(${TABLE})
set(errors "")
# Internal headers that no header may include (only the sources of their own folder), so that
# their types cannot reach another folder even through a public header: the input file's
# legacy shape (input::Case) stays inside lib/input; every other folder takes the components'
# configurations (input/config.hpp).
set(SOURCE_ONLY_HEADERS input/detail/case.hpp)

# The lines of `f` as a list (';' and brackets would split or join CMake list elements).
function(read_lines f out)
  file(READ ${f} text)
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "[" "(" text "${text}")
  string(REPLACE "]" ")" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

foreach(layer IN LISTS LAYERS)
  set(allowed ${layer} ${CLOSURE_${layer}} taifun)  # taifun/: the generated version header
  file(GLOB_RECURSE files ${SOURCE_DIR}/lib/${layer}/*.cpp ${SOURCE_DIR}/lib/${layer}/*.hpp)
  foreach(f IN LISTS files)
    read_lines(${f} lines)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    set(n 0)
    foreach(line IN LISTS lines)
      math(EXPR n "${n} + 1")
      if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([A-Za-z0-9_]+)/([^\"]*)\"")
        set(used ${CMAKE_MATCH_1})
        set(path ${CMAKE_MATCH_2})
        if(NOT used IN_LIST allowed)
          string(APPEND errors
            "${rel}:${n}: ${layer} includes a header of '${used}', which ${layer} does not "
            "depend on (${layer} uses: ${CLOSURE_${layer}}); move the code to the layer it "
            "belongs to or declare the dependency in CMakeLists.txt (no cycles)\n")
        elseif(path MATCHES "(^|/)detail/" AND NOT used STREQUAL layer)
          string(APPEND errors
            "${rel}:${n}: ${layer} includes '${used}/${path}', an internal header of ${used} "
            "(under detail/); use the public headers of lib/${used} or move the code there\n")
        elseif("${used}/${path}" IN_LIST SOURCE_ONLY_HEADERS AND rel MATCHES "\\.hpp$")
          string(APPEND errors
            "${rel}:${n}: a header includes '${used}/${path}', which only the sources of "
            "lib/${used} may include (its types stay inside lib/${used})\n")
        endif()
      elseif(line MATCHES "^[ \t]*#[ \t]*include[ \t]*<(hdf5|H5)[A-Za-z0-9_]*\\.h>"
             AND NOT rel STREQUAL "lib/h5/hdf5.cpp")
        string(APPEND errors
          "${rel}:${n}: includes an HDF5 header; only lib/h5/hdf5.cpp may (HDF5 is private to h5)\n")
      endif()
    endforeach()
  endforeach()
endforeach()

# The tools use the library through its public headers only.
file(GLOB_RECURSE tool_files ${SOURCE_DIR}/tools/*.cpp ${SOURCE_DIR}/tools/*.hpp)
foreach(f IN LISTS tool_files)
  read_lines(${f} lines)
  file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([A-Za-z0-9_]+)/([^\"]*)\"")
      set(used ${CMAKE_MATCH_1})
      set(path ${CMAKE_MATCH_2})
      if(path MATCHES "(^|/)detail/")
        string(APPEND errors
          "${rel}:${n}: a tool includes '${used}/${path}', an internal header of lib/${used} "
          "(under detail/); tools use the public headers\n")
      endif()
    endif()
  endforeach()
endforeach()

if(errors)
  message(FATAL_ERROR "layering violated:\n${errors}")
endif()
