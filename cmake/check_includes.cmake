cmake_policy(VERSION 3.18)
# Build-time check of the layering (cmake/layering.cmake): every #include "<folder>/..." in
# lib/<layer> must name <layer> itself or a layer it depends on; only lib/io/hdf5.cpp includes
# HDF5. Run as cmake -DSOURCE_DIR=... -DTABLE=<layering_table.cmake> -P check_includes.cmake.
include(${TABLE})
set(errors "")
foreach(layer IN LISTS LAYERS)
  set(allowed ${layer} ${CLOSURE_${layer}} taifun)  # taifun/: the generated version header
  file(GLOB_RECURSE files ${SOURCE_DIR}/lib/${layer}/*.cpp ${SOURCE_DIR}/lib/${layer}/*.hpp)
  foreach(f IN LISTS files)
    file(READ ${f} text)
    # One list element per line (';' and brackets would split or join CMake list elements).
    string(REPLACE ";" "," text "${text}")
    string(REPLACE "[" "(" text "${text}")
    string(REPLACE "]" ")" text "${text}")
    string(REPLACE "\n" ";" lines "${text}")
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    set(n 0)
    foreach(line IN LISTS lines)
      math(EXPR n "${n} + 1")
      if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([A-Za-z0-9_]+)/")
        set(used ${CMAKE_MATCH_1})
        if(NOT used IN_LIST allowed)
          string(APPEND errors
            "${rel}:${n}: ${layer} includes a header of '${used}', which ${layer} does not "
            "depend on (${layer} uses: ${CLOSURE_${layer}}); move the code to the layer it "
            "belongs to or declare the dependency in CMakeLists.txt (no cycles)\n")
        endif()
      elseif(line MATCHES "^[ \t]*#[ \t]*include[ \t]*<(hdf5|H5)[A-Za-z0-9_]*\\.h>"
             AND NOT rel STREQUAL "lib/io/hdf5.cpp")
        string(APPEND errors
          "${rel}:${n}: includes an HDF5 header; only lib/io/hdf5.cpp may (HDF5 is private to io)\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(errors)
  message(FATAL_ERROR "layering violated:\n${errors}")
endif()
