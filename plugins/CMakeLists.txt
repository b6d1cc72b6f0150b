# Every folder with a CMakeLists.txt is built (plugins, and helper libraries such as
# envs/ode_support, used by the plugins beside it).
foreach(kind envs agents boundaries interventions)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${kind}
       ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*)
  list(SORT children)
  foreach(child ${children})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${child}/CMakeLists.txt)
      add_subdirectory(${kind}/${child})
    endif()
  endforeach()
endforeach()
