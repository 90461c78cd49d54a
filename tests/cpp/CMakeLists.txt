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
