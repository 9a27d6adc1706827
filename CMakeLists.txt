cmake_minimum_required(VERSION 3.10)
project(embedded_stereo CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

# EMBEDDED_STEREO_CORE_ONLY=ON builds the ROS-free layers (core, backends, their tests, the
# benchmark) with plain CMake, for quick development of the algorithms.
option(EMBEDDED_STEREO_CORE_ONLY "Build only the ROS-free core, backends and their tests" OFF)
if(EMBEDDED_STEREO_CORE_ONLY)
  include(cmake/core_only.cmake)
  return()
endif()

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib sensor_msgs stereo_msgs std_msgs image_transport cv_bridge
  image_geometry message_filters dynamic_reconfigure diagnostic_updater rosbag
  camera_info_manager tf2 tf2_ros tf2_sensor_msgs tf2_geometry_msgs geometry_msgs message_generation)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Messages, services and dynamic_reconfigure: every file in msg/, srv/ and cfg/.
file(GLOB MSG_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
add_message_files(FILES ${MSG_FILES})
file(GLOB SRV_FILES RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
add_service_files(FILES ${SRV_FILES})
generate_messages(DEPENDENCIES std_msgs sensor_msgs stereo_msgs geometry_msgs)
file(GLOB CFG_FILES ${PROJECT_SOURCE_DIR}/cfg/*.cfg)
if(CFG_FILES)
  generate_dynamic_reconfigure_options(${CFG_FILES})
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES embedded_stereo_core embedded_stereo_backends embedded_stereo_capture embedded_stereo_ros
  CATKIN_DEPENDS roscpp nodelet pluginlib sensor_msgs stereo_msgs std_msgs image_transport
                 cv_bridge image_geometry message_filters dynamic_reconfigure
                 diagnostic_updater camera_info_manager tf2 tf2_ros tf2_sensor_msgs tf2_geometry_msgs
                 geometry_msgs message_runtime
  DEPENDS OpenCV)

# The real source directory (the workspace links to the repository), for ../shared/data.
# (The workspace's package folder holds links to the repository's entries: CMakeLists.txt's
# real path is in the repository.)
get_filename_component(EMBEDDED_STEREO_CMAKELISTS ${PROJECT_SOURCE_DIR}/CMakeLists.txt REALPATH)
get_filename_component(EMBEDDED_STEREO_REAL_SOURCE_DIR ${EMBEDDED_STEREO_CMAKELISTS} DIRECTORY)
set(EMBEDDED_STEREO_SHARED_DATA "${EMBEDDED_STEREO_REAL_SOURCE_DIR}/../shared/data")
set(REAL_SOURCE ${EMBEDDED_STEREO_REAL_SOURCE_DIR})

include_directories(include ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ---- core: ROS-free algorithms (OpenCV + Eigen only) ----------------------------------------
include(cmake/core_libraries.cmake)

# Backend plugins (pluginlib), apart from the core.
file(GLOB BACKEND_PLUGIN_SOURCES ${PROJECT_SOURCE_DIR}/src/backends/plugins/*.cpp)
if(BACKEND_PLUGIN_SOURCES)
  add_library(embedded_stereo_backend_plugins ${BACKEND_PLUGIN_SOURCES})
  target_link_libraries(embedded_stereo_backend_plugins embedded_stereo_backends ${catkin_LIBRARIES})
endif()

# ---- ros: message conversions (pure functions) and nodelets ---------------------------------
file(GLOB ROS_SOURCES ${PROJECT_SOURCE_DIR}/src/ros/conversions/*.cpp)
add_library(embedded_stereo_ros ${ROS_SOURCES})
target_link_libraries(embedded_stereo_ros embedded_stereo_backends embedded_stereo_capture ${catkin_LIBRARIES})
add_dependencies(embedded_stereo_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

file(GLOB NODELET_SOURCES ${PROJECT_SOURCE_DIR}/src/ros/nodelets/*.cpp)
if(NODELET_SOURCES)
  add_library(embedded_stereo_nodelets ${NODELET_SOURCES})
  target_link_libraries(embedded_stereo_nodelets embedded_stereo_ros ${catkin_LIBRARIES})
  add_dependencies(embedded_stereo_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
endif()

# ---- tools: command-line programs over the same core ----------------------------------------
# Every src/tools/<name>_main.cpp becomes the executable <name>.
file(GLOB TOOL_MAINS ${PROJECT_SOURCE_DIR}/src/tools/*_main.cpp)
# Their code, in folders by what it is (evaluation/, bag/, calibration/, cli/); headers only
# the tools use sit beside their sources and are included as "<folder>/<name>.h".
file(GLOB TOOL_LIB_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/*/*.cpp)
if(TOOL_LIB_SOURCES)
  add_library(embedded_stereo_tools ${TOOL_LIB_SOURCES})
  target_include_directories(embedded_stereo_tools PRIVATE ${PROJECT_SOURCE_DIR}/src/tools)
  target_link_libraries(embedded_stereo_tools embedded_stereo_ros ${catkin_LIBRARIES})
  add_dependencies(embedded_stereo_tools ${PROJECT_NAME}_generate_messages_cpp)
  set(TOOLS_LIB embedded_stereo_tools)
endif()
foreach(main ${TOOL_MAINS})
  get_filename_component(name ${main} NAME_WE)
  string(REGEX REPLACE "_main$" "" name ${name})
  add_executable(${name} ${main})
  target_link_libraries(${name} ${TOOLS_LIB} embedded_stereo_ros ${catkin_LIBRARIES} yaml-cpp)
  add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp)
endforeach()

# ---- benchmark (not a test) ------------------------------------------------------------------
find_package(benchmark QUIET)
file(GLOB BENCH_SOURCES ${PROJECT_SOURCE_DIR}/benchmark/*.cpp)
if(BENCH_SOURCES)
  add_executable(stereo_benchmark ${BENCH_SOURCES})
  target_link_libraries(stereo_benchmark embedded_stereo_backends ${OpenCV_LIBRARIES})
  add_dependencies(stereo_benchmark fpga_emulator)  # the FPGA section runs it
endif()

# ---- install: everything a user runs, so that a released package (bloom, Debian) runs its
# own tools and demo (scripts/install_check.sh runs both from the install space alone) --------
install(TARGETS embedded_stereo_core embedded_stereo_backends embedded_stereo_capture embedded_stereo_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
foreach(main ${TOOL_MAINS})
  get_filename_component(name ${main} NAME_WE)
  string(REGEX REPLACE "_main$" "" name ${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
if(TARGET stereo_benchmark)
  install(TARGETS stereo_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
install(TARGETS fpga_emulator RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES ${FPGA_INTERFACE_HEADER} DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/embedded_stereo/hw)
# The plot script `evaluate` runs and the demo (`rosrun embedded_stereo run_demo`).
catkin_install_python(PROGRAMS ${REAL_SOURCE}/scripts/plot_evaluation.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS ${REAL_SOURCE}/scripts/run_demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
foreach(lib embedded_stereo_nodelets embedded_stereo_backend_plugins embedded_stereo_tools)
  if(TARGET ${lib})
    install(TARGETS ${lib}
      ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  endif()
endforeach()
# Files and folders from the real source folder (REAL_SOURCE): the workspace's package folder
# links to them, and install(DIRECTORY) would copy a link as a link.
install(DIRECTORY ${REAL_SOURCE}/include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES ${REAL_SOURCE}/nodelet_plugins.xml ${REAL_SOURCE}/backend_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY ${REAL_SOURCE}/launch ${REAL_SOURCE}/config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- tests: every test/<layer>/*_test.cpp is a gtest; every test/rostest/*.test a rostest ---
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(std_srvs REQUIRED)  # rosbag play's pause service, used by the rostest nodes
  include_directories(${std_srvs_INCLUDE_DIRS})
  set(TEST_DEFS EMBEDDED_STEREO_SHARED_DATA="${EMBEDDED_STEREO_SHARED_DATA}"
                EMBEDDED_STEREO_SOURCE_DIR="${EMBEDDED_STEREO_REAL_SOURCE_DIR}"
                EMBEDDED_STEREO_FPGA_EMULATOR="${FPGA_EMULATOR_COMMAND}"
                EMBEDDED_STEREO_FPGA_VERILOG_INCLUDE="${FPGA_INTERFACE_VERILOG}")
  file(GLOB TEST_SUPPORT ${PROJECT_SOURCE_DIR}/test/support/*.cpp)
  add_library(embedded_stereo_test_support ${TEST_SUPPORT} test/support/test_data.h)
  set_target_properties(embedded_stereo_test_support PROPERTIES LINKER_LANGUAGE CXX)
  target_compile_definitions(embedded_stereo_test_support PUBLIC ${TEST_DEFS})
  target_link_libraries(embedded_stereo_test_support embedded_stereo_backends embedded_stereo_capture ${OpenCV_LIBRARIES})
  foreach(layer core backends capture ros tools)
    file(GLOB_RECURSE LAYER_TESTS ${PROJECT_SOURCE_DIR}/test/${layer}/*_test.cpp)
    foreach(t ${LAYER_TESTS})
      get_filename_component(name ${t} NAME_WE)
      catkin_add_gtest(${name} ${t})
      target_link_libraries(${name} embedded_stereo_test_support embedded_stereo_ros
                            ${TOOLS_LIB} ${catkin_LIBRARIES} gtest_main)
      add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp fpga_emulator)
    endforeach()
  endforeach()
  # rostests: nodes they need are in test/rostest/*_node.cpp (built as executables).
  file(GLOB ROSTEST_NODES ${PROJECT_SOURCE_DIR}/test/rostest/*_node.cpp)
  foreach(n ${ROSTEST_NODES})
    get_filename_component(name ${n} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${n})
    target_compile_definitions(${name} PRIVATE ${TEST_DEFS})
    target_link_libraries(${name} embedded_stereo_test_support embedded_stereo_ros ${TOOLS_LIB}
                          ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp)
    add_dependencies(tests ${name})
  endforeach()
  file(GLOB ROSTESTS ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  foreach(t ${ROSTESTS})
    add_rostest(${t})
  endforeach()
  # The rostests and their nodes are installed too (built by the `tests` target), so that
  # scripts/install_check.sh runs a rostest from the install space alone.
  set(ROSTEST_NODE_TARGETS "")
  foreach(n ${ROSTEST_NODES})
    get_filename_component(name ${n} NAME_WE)
    list(APPEND ROSTEST_NODE_TARGETS ${name})
  endforeach()
  install(TARGETS embedded_stereo_test_support ${ROSTEST_NODE_TARGETS} OPTIONAL
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(DIRECTORY ${REAL_SOURCE}/test/rostest/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/rostest
    FILES_MATCHING PATTERN "*.test" PATTERN "*.xml")
endif()

# ---- one target for a set of targets (scripts/sanitize.sh) ----------------------------------
# `make a b c` builds its goals one after the other, each on its own; as the dependencies of
# one goal they build in parallel (-j). scripts/sanitize.sh names its targets here.
set(EMBEDDED_STEREO_TARGET_SET "" CACHE STRING
    "targets that the embedded_stereo_target_set target builds (a ;-list)")
if(EMBEDDED_STEREO_TARGET_SET)
  add_custom_target(embedded_stereo_target_set)
  add_dependencies(embedded_stereo_target_set ${EMBEDDED_STEREO_TARGET_SET})
endif()
