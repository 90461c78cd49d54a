# The C++ core. One header per concept in include/taskwrench/, sources and private headers in src/.

# --- Bullet as an imported target (its Debian config only sets variables) ---------------------
if(NOT TARGET taskwrench::bullet)
  add_library(taskwrench_bullet INTERFACE)
  add_library(taskwrench::bullet ALIAS taskwrench_bullet)
  target_include_directories(taskwrench_bullet SYSTEM INTERFACE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
  target_compile_definitions(taskwrench_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
  # Only the parts we use (the config also lists libraries Debian ships in other packages).
  foreach(lib BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
    find_library(_tw_bullet_${lib} NAMES ${lib} HINTS "${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS}" REQUIRED)
    target_link_libraries(taskwrench_bullet INTERFACE "${_tw_bullet_${lib}}")
  endforeach()
endif()

# --- grasp analysis: contacts, wrench spaces, coverage, batch evaluation; and the one Shape type
# (shape.hpp) that the hand model, the collision scene and the demonstrations share ----------
add_library(taskwrench_core
  src/shape.cpp
  src/contact.cpp
  src/qhull_backend.cpp
  src/grasp_wrench_space.cpp
  src/gauge_kernel.cpp
  src/coverage.cpp
  src/task_metrics.cpp
  src/batch.cpp
)
add_library(taskwrench::core ALIAS taskwrench_core)
target_include_directories(taskwrench_core
  PUBLIC  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(taskwrench_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE Qhull::qhull_r)
target_compile_options(taskwrench_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
# The hot kernel: vectorise the block loop and fuse multiply-adds (portable ISA, clones per CPU).
set_source_files_properties(src/gauge_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-O3;-ffp-contract=fast>")

# --- model: object meshes, mass properties, thumb regions, hand URDF and kinematics -----------
# assimp, urdfdom, nlohmann-json and Qhull stay PRIVATE: no third-party type appears in these
# public headers.
add_library(taskwrench_model
  src/json.cpp
  src/hull3d.cpp
  src/mesh.cpp
  src/ply_reader.cpp
  src/xml_guard.cpp
  src/mass_properties.cpp
  src/thumb_regions.cpp
  src/hand_model.cpp
  src/hand_urdf.cpp
  src/hand_build.cpp
  src/hand_sidecar.cpp
  src/hand_kinematics.cpp
)
add_library(taskwrench::model ALIAS taskwrench_model)
target_include_directories(taskwrench_model PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_include_directories(taskwrench_model SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(taskwrench_model
  PUBLIC  taskwrench::core
  PRIVATE assimp::assimp urdfdom::urdfdom_model Qhull::qhull_r nlohmann_json::nlohmann_json)
target_compile_options(taskwrench_model PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# --- collision: the object as a Bullet BVH mesh, hand links as convex shapes, contact queries --
# Bullet stays PRIVATE: the public header (collision_scene.hpp) speaks Eigen only.
add_library(taskwrench_collision
  src/collision_mesh.cpp
  src/collision_scene.cpp
)
add_library(taskwrench::collision ALIAS taskwrench_collision)
target_include_directories(taskwrench_collision
  PUBLIC  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(taskwrench_collision PUBLIC taskwrench::core PRIVATE taskwrench::model taskwrench::bullet)
target_compile_options(taskwrench_collision PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# --- the planner: auto-grasp and the thumb-constrained search ---------------------------------
add_library(taskwrench_planner
  src/plan_request.cpp
  src/preshapes.cpp
  src/hand_scene.cpp
  src/planner_contacts.cpp
  src/grasper.cpp
  src/planner_ranking.cpp
  src/grasp_planner.cpp
)
add_library(taskwrench::planner ALIAS taskwrench_planner)
target_include_directories(taskwrench_planner PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(taskwrench_planner
  PUBLIC taskwrench::core taskwrench::model taskwrench::collision)
target_compile_options(taskwrench_planner PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# --- sim: demonstrations in Bullet dynamics ---------------------------------------------------
# Bullet stays PRIVATE: demonstration.hpp speaks Eigen only.
add_library(taskwrench_sim src/demonstration.cpp)
add_library(taskwrench::sim ALIAS taskwrench_sim)
target_include_directories(taskwrench_sim
  PUBLIC  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(taskwrench_sim PUBLIC taskwrench::core PRIVATE taskwrench::bullet)
target_compile_options(taskwrench_sim PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)

# --- execution: the planned grasp executed under a disturbance sequence (the Table 1 analogue):
# the protocol once (execution_protocol), its Bullet backend, and the trials. Bullet stays
# PRIVATE: execution.hpp and execution_protocol.hpp speak Eigen only.
add_library(taskwrench_execution
  src/execution_protocol.cpp
  src/bullet_backend.cpp
  src/execution.cpp
  src/coverage_protocol.cpp
)
add_library(taskwrench::execution ALIAS taskwrench_execution)
target_include_directories(taskwrench_execution
  PUBLIC  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(taskwrench_execution PUBLIC taskwrench::planner PRIVATE taskwrench::bullet)
target_compile_options(taskwrench_execution PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
