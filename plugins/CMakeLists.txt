# MuJoCo, the optional second physics backend of the MuJoCo-task envs (Debian's libmujoco-dev).
# Found by hand: the package's CMake config names /usr/include/libqhull_r/, which no Debian 12
# package installs, so find_package(mujoco) fails at generate time.
option(SPOTTER_WITH_MUJOCO "Build the mujoco-* env plugins when MuJoCo is found" ON)
if(SPOTTER_WITH_MUJOCO)
  find_path(SPOTTER_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(SPOTTER_MUJOCO_LIBRARY mujoco)
  if(SPOTTER_MUJOCO_INCLUDE_DIR AND SPOTTER_MUJOCO_LIBRARY)
    add_library(spotter_mujoco INTERFACE)
    target_include_directories(spotter_mujoco SYSTEM INTERFACE ${SPOTTER_MUJOCO_INCLUDE_DIR})
    target_link_libraries(spotter_mujoco INTERFACE ${SPOTTER_MUJOCO_LIBRARY})
    message(STATUS "MuJoCo: ${SPOTTER_MUJOCO_LIBRARY} (the mujoco-* env plugins are built)")
  else()
    set(SPOTTER_WITH_MUJOCO OFF)
    message(STATUS "MuJoCo not found (Debian: libmujoco-dev; scripts/setup.sh installs it): "
                   "the mujoco-* env plugins are skipped")
  endif()
endif()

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
