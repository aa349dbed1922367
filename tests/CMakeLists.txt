# Test executables, one per module; CTest labels: unit, integration, render, server, web, slow.
foreach(dir common io tools map imu lidar registration vision backend odometry render sim server web
        integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
