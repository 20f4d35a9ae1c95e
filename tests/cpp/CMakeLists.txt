find_package(GTest REQUIRED)
include(GoogleTest)

function(cablenav_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE ${CABLENAV_TEST_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CABLENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

set(CABLENAV_TEST_LIBS cablenav_problem)
cablenav_add_test(test_feasibility)
cablenav_add_test(test_problem_file)
