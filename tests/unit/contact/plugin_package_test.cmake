# CTest script (tests/extra.cmake): `cmake --install` must give a package that an out-of-tree plugin
# can find_package() and build against, and the installed seedbed must load that plugin by path.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P plugin_package_test.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} is not set")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/seedbed include/seedbed/contact/model.h include/seedbed/plugins/eepa/eepa_kernel.h
        share/seedbed/scripts/plot_contact.py lib/cmake/seedbed/seedbedConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/plugins/examples/walton_braun -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(plugin ${WORK_DIR}/build/walton_braun.so)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the example build did not produce ${plugin}")
endif()

file(WRITE ${WORK_DIR}/walton_braun.yaml "
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
contact:
  plugins: [build/walton_braun.so]
  pairs:
    - materials: [soil, soil]
      model: walton_braun
      params: {loading_stiffness: 2000}
bodies:
  a: {radius: 0.005, material: soil}
  b: {radius: 0.005, material: soil}
motion: ${SOURCE_DIR}/configs/contact/eepa_cycle.csv
")
run(${prefix}/bin/seedbed contact ${WORK_DIR}/walton_braun.yaml --list-models)
if(NOT run_output MATCHES "walton_braun +Walton-Braun[^\n]*plugin ${WORK_DIR}/build/walton_braun.so")
  message(FATAL_ERROR "--list-models does not show the plugin:\n${run_output}")
endif()
run(${prefix}/bin/seedbed contact ${WORK_DIR}/walton_braun.yaml -o ${WORK_DIR}/forces.csv)
file(STRINGS ${WORK_DIR}/forces.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 2002)
  message(FATAL_ERROR "forces.csv has ${n} lines, expected a header and 2001 rows")
endif()
foreach(branch loading unloading separated)
  if(NOT ";${rows};" MATCHES ",${branch};")
    message(FATAL_ERROR "forces.csv has no '${branch}' row")
  endif()
endforeach()
message(STATUS "installed package: the example plugin builds with find_package(seedbed) and loads")
