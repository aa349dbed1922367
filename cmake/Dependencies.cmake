# Every third-party dependency is found here, once. Modules link the imported targets.
# All come from Debian packages installed by scripts/install-deps.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(SQLite3 REQUIRED)

# Ceres (backend only). Debian's CeresConfig pulls glog/gflags in.
find_package(Ceres 2.0 REQUIRED)

# PCL: only the components we use; io is confined to one translation unit in estimator/io.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree io)

# OpenCV (vision only).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video features2d calib3d)

# OSMesa (render only). Never libGL next to it: GL dispatch would break.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# assimp (export only).
find_package(assimp REQUIRED)

# Embree (sim ray casting).
find_package(embree 3 REQUIRED)

# cpp-httplib: Debian ships it as a compiled library with a pkg-config file.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# rosbag_storage: Debian's pkg-config file is broken, so assemble an imported target by hand.
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h)
# roslz4 and bz2: the bag check (estimator/io/bag_validate.cpp) decompresses chunks itself.
set(_emvlio_ros_libs rosbag_storage rostime roscpp_serialization cpp_common console_bridge
  roslz4 bz2)
set(ROSBAG_LIBRARIES "")
foreach(lib ${_emvlio_ros_libs})
  find_library(ROSLIB_${lib} ${lib} REQUIRED)
  list(APPEND ROSBAG_LIBRARIES ${ROSLIB_${lib}})
endforeach()
add_library(emvlio_rosbag INTERFACE)
target_include_directories(emvlio_rosbag SYSTEM INTERFACE
  ${ROSBAG_INCLUDE_DIR}
  /usr/include/pluginlib /usr/include/class_loader /usr/include/ament_index_cpp
  /usr/include/rcpputils /usr/include/rcutils)
target_link_libraries(emvlio_rosbag INTERFACE ${ROSBAG_LIBRARIES})

if(EMVLIO_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
# Google Benchmark is part of the product: 'emvlio bench' runs its suites.
find_package(benchmark REQUIRED)
