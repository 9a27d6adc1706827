# Plain-CMake build of the ROS-free layers and their tests (no catkin, no ROS):
#   cmake -S . -B /tmp/build_core -DEMBEDDED_STEREO_CORE_ONLY=ON && make -C /tmp/build_core -j2
#   ctest --test-dir /tmp/build_core
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(cmake/core_libraries.cmake)
enable_testing()

# (The workspace's package folder holds links to the repository's entries: CMakeLists.txt's
# real path is in the repository.)
get_filename_component(EMBEDDED_STEREO_CMAKELISTS ${PROJECT_SOURCE_DIR}/CMakeLists.txt REALPATH)
get_filename_component(EMBEDDED_STEREO_REAL_SOURCE_DIR ${EMBEDDED_STEREO_CMAKELISTS} DIRECTORY)
file(GLOB TEST_SUPPORT ${PROJECT_SOURCE_DIR}/test/support/*.cpp)
add_library(embedded_stereo_test_support ${TEST_SUPPORT} ${PROJECT_SOURCE_DIR}/test/support/test_data.h)
set_target_properties(embedded_stereo_test_support PROPERTIES LINKER_LANGUAGE CXX)
target_compile_definitions(embedded_stereo_test_support PUBLIC
  EMBEDDED_STEREO_SHARED_DATA="${EMBEDDED_STEREO_REAL_SOURCE_DIR}/../shared/data"
  EMBEDDED_STEREO_SOURCE_DIR="${EMBEDDED_STEREO_REAL_SOURCE_DIR}"
  EMBEDDED_STEREO_FPGA_EMULATOR="${FPGA_EMULATOR_COMMAND}"
                EMBEDDED_STEREO_FPGA_VERILOG_INCLUDE="${FPGA_INTERFACE_VERILOG}")
target_link_libraries(embedded_stereo_test_support embedded_stereo_backends embedded_stereo_capture ${OpenCV_LIBRARIES})
foreach(layer core backends capture)
  file(GLOB_RECURSE LAYER_TESTS ${PROJECT_SOURCE_DIR}/test/${layer}/*_test.cpp)
  foreach(t ${LAYER_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_executable(${name} ${t})
    target_link_libraries(${name} embedded_stereo_test_support GTest::gtest GTest::gtest_main Threads::Threads)
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
endforeach()
file(GLOB BENCH_SOURCES ${PROJECT_SOURCE_DIR}/benchmark/*.cpp)
if(BENCH_SOURCES)
  add_executable(stereo_benchmark ${BENCH_SOURCES})
  target_link_libraries(stereo_benchmark embedded_stereo_backends ${OpenCV_LIBRARIES})
  add_dependencies(stereo_benchmark fpga_emulator)  # the FPGA section runs it
endif()
