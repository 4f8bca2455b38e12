# One folder per built-in contact model; each calls seedbed_builtin_model() (see
# cmake/SeedbedModels.cmake). plugins/examples/ holds out-of-tree plugin examples built by tests.
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND
     EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt AND NOT child STREQUAL "examples")
    add_subdirectory(${child})
  endif()
endforeach()
