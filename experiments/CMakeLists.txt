# Closed-loop control experiments: controllers (control/), plants (plants/), configs (configs/).
# control/CMakeLists.txt creates the seedbed_experiments library; plants/ adds to it.
foreach(dir control plants)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
