find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

add_executable(taskwrench_core_tests
  test_contact.cpp
  test_grasp_wrench_space.cpp
  test_coverage.cpp
  test_batch.cpp
)
target_link_libraries(taskwrench_core_tests PRIVATE taskwrench::core GTest::gtest_main)
gtest_discover_tests(taskwrench_core_tests DISCOVERY_TIMEOUT 60)

# --- model tests (meshes, mass properties, thumb regions, hand model): suites named Model* ----
add_executable(taskwrench_model_tests
  test_mesh.cpp
  test_hand_model.cpp
  test_robust_inputs.cpp
)
target_link_libraries(taskwrench_model_tests PRIVATE taskwrench::model GTest::gtest_main)
# Test data: the bundled assets, found from the source tree.
target_compile_definitions(taskwrench_model_tests PRIVATE
  TASKWRENCH_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(taskwrench_model_tests DISCOVERY_TIMEOUT 60)

# --- collision tests (Bullet contacts on analytic meshes): suites named Collision* -------------
add_executable(taskwrench_collision_tests test_collision.cpp)
target_link_libraries(taskwrench_collision_tests PRIVATE taskwrench::collision GTest::gtest_main)
gtest_discover_tests(taskwrench_collision_tests DISCOVERY_TIMEOUT 60)

# --- demonstration recorder tests (Bullet dynamics): suites named Sim* ------------------------
add_executable(taskwrench_sim_tests test_demonstration.cpp)
target_link_libraries(taskwrench_sim_tests PRIVATE taskwrench::sim GTest::gtest_main)
gtest_discover_tests(taskwrench_sim_tests DISCOVERY_TIMEOUT 60)

# --- planner tests (auto-grasp, search): suites named Planner* ----------------------------------
add_executable(taskwrench_planner_tests test_planner.cpp test_preshapes.cpp test_patch_corners.cpp)
target_link_libraries(taskwrench_planner_tests PRIVATE taskwrench::planner GTest::gtest_main)
# The patch reduction is private to the planner: its tests include its header from the sources.
target_include_directories(taskwrench_planner_tests PRIVATE "${PROJECT_SOURCE_DIR}/cpp/src")
target_compile_definitions(taskwrench_planner_tests PRIVATE
  TASKWRENCH_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(taskwrench_planner_tests DISCOVERY_TIMEOUT 60)

# --- execution tests (grasps executed in Bullet dynamics): suites named Exec* -----------------
add_executable(taskwrench_execution_tests test_execution.cpp test_execution_protocol.cpp
               test_coverage_protocol.cpp test_contact_pieces.cpp)
target_link_libraries(taskwrench_execution_tests PRIVATE taskwrench::execution taskwrench::bullet
                      GTest::gtest_main)
# The contact pieces are private to the Bullet backend: their test includes the sources' header.
target_include_directories(taskwrench_execution_tests PRIVATE "${PROJECT_SOURCE_DIR}/cpp/src")
target_compile_definitions(taskwrench_execution_tests PRIVATE
  TASKWRENCH_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
gtest_discover_tests(taskwrench_execution_tests DISCOVERY_TIMEOUT 60)
