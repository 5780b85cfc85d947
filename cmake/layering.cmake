# One static library per folder of lib/ (target taifun_<folder>) with declared dependencies, and
# two checks that make the declared graph the real one:
#  * at configure time: a layer may only use layers declared before it (taifun_layer is called
#    bottom up), so a dependency cycle cannot be declared: it is a configure error;
#  * at build time (target taifun_layering, a dependency of every layer): cmake/check_includes.cmake
#    fails the build when a file of lib/<folder> includes a header of a folder that <folder> does
#    not depend on (directly or through its dependencies), includes a header under another
#    folder's detail/ (its internals; the tools may include none either), or when a file other
#    than lib/h5/hdf5.cpp includes an HDF5 header.
# So an undeclared use or a use against the layering stops the build instead of linking anyway.

set(TAIFUN_LAYERS "")
set(TAIFUN_LAYER_NAMES "")

function(taifun_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/lib/${name})
    message(FATAL_ERROR "taifun_layer(${name}): no folder lib/${name}")
  endif()
  set(closure "")
  foreach(dep IN LISTS L_DEPS)
    if(NOT dep IN_LIST TAIFUN_LAYER_NAMES)
      message(FATAL_ERROR
        "taifun_layer(${name}): '${dep}' is not a layer below ${name} (layers so far: "
        "${TAIFUN_LAYER_NAMES}). A layer may use only the layers declared before it; "
        "using a layer above would make a dependency cycle.")
    endif()
    list(APPEND closure ${dep} ${TAIFUN_LAYER_CLOSURE_${dep}})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set(TAIFUN_LAYER_CLOSURE_${name} "${closure}" PARENT_SCOPE)

  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/${name}/*.cpp)
  add_library(taifun_${name} STATIC ${sources})
  foreach(dep IN LISTS L_DEPS)
    target_link_libraries(taifun_${name} PUBLIC taifun_${dep})
  endforeach()
  target_compile_options(taifun_${name} PRIVATE ${TAIFUN_WARNINGS})
  set(TAIFUN_LAYERS ${TAIFUN_LAYERS} taifun_${name} PARENT_SCOPE)
  set(TAIFUN_LAYER_NAMES ${TAIFUN_LAYER_NAMES} ${name} PARENT_SCOPE)
endfunction()

function(taifun_layers_done)
  file(GLOB lib_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/lib/*)
  set(table "set(LAYERS \"${TAIFUN_LAYER_NAMES}\")\n")
  foreach(dir IN LISTS lib_dirs)
    get_filename_component(folder ${dir} NAME)
    if(IS_DIRECTORY ${dir} AND NOT folder IN_LIST TAIFUN_LAYER_NAMES)
      message(FATAL_ERROR "lib/${folder} is no layer: add taifun_layer(${folder} DEPS ...)")
    endif()
  endforeach()
  foreach(name IN LISTS TAIFUN_LAYER_NAMES)
    string(APPEND table "set(CLOSURE_${name} \"${TAIFUN_LAYER_CLOSURE_${name}}\")\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/layering_table.cmake "${table}")
  file(GLOB_RECURSE all CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/*.cpp
       ${PROJECT_SOURCE_DIR}/lib/*.hpp ${PROJECT_SOURCE_DIR}/tools/*.cpp ${PROJECT_SOURCE_DIR}/tools/*.hpp)
  add_custom_command(
    OUTPUT ${PROJECT_BINARY_DIR}/layering.stamp
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DTABLE=${PROJECT_BINARY_DIR}/layering_table.cmake
            -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${PROJECT_BINARY_DIR}/layering.stamp
    DEPENDS ${all} ${PROJECT_BINARY_DIR}/layering_table.cmake
            ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake
    COMMENT "Checking the layering of lib/ (cmake/layering.cmake)"
    VERBATIM)
  add_custom_target(taifun_layering DEPENDS ${PROJECT_BINARY_DIR}/layering.stamp)
  foreach(t IN LISTS TAIFUN_LAYERS)
    add_dependencies(${t} taifun_layering)
  endforeach()
endfunction()
