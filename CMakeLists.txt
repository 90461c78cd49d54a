cmake_minimum_required(VERSION 3.18)
project(taskwrench VERSION 0.1.0 LANGUAGES CXX)

# A compiler cache where one is installed (debian-packages.txt lists ccache): the Python module,
# the ctest tree, the wheel and a second checkout compile the same sources, so each after the first
# is mostly cache hits. base_dir makes the cache keys independent of the checkout's path.
find_program(TASKWRENCH_CCACHE ccache)
if(TASKWRENCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${CMAKE_SOURCE_DIR};CCACHE_NOHASHDIR=1;${TASKWRENCH_CCACHE}")
endif()

option(TASKWRENCH_BUILD_PYTHON "Build the pybind11 module taskwrench._core" ON)
option(TASKWRENCH_BUILD_TESTS "Build the GoogleTest suite (run with ctest)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Every third-party dependency comes from Debian (debian-packages.txt) through its own CMake config.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED CONFIG)        # we link only the reentrant Qhull::qhull_r
find_package(Threads REQUIRED)
find_package(assimp REQUIRED CONFIG)       # meshes (objects, hand collision geometry)
find_package(urdfdom REQUIRED CONFIG)      # hand models
find_package(nlohmann_json 3.2 REQUIRED CONFIG)  # sidecar files (header-only)
# Bullet ships a double-precision build beside the float one; we use doubles throughout.
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)

add_subdirectory(cpp)

if(TASKWRENCH_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()

if(TASKWRENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

# The bundled assets travel with the Python package (a source checkout uses its own folder first).
if(TASKWRENCH_BUILD_PYTHON)
  install(DIRECTORY assets/ DESTINATION taskwrench/assets)
endif()
