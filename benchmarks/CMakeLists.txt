add_executable(cablenav_benchmark cablenav_benchmark.cpp)
target_link_libraries(cablenav_benchmark PRIVATE cablenav::problem)
install(TARGETS cablenav_benchmark RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(bench_constraint bench_constraint.cpp ConstraintTiming.cpp)
target_link_libraries(bench_constraint PRIVATE cablenav::problem)

add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE cablenav::problem)
# certified checks: the Arb comparison links Arb here only (the certifier itself uses Boost.Interval)
add_executable(bench_certify bench_certify.cpp)
target_link_libraries(bench_certify PRIVATE cablenav::problem flint-arb flint)

# the chart polytope against its previous implementation (kept in tests/cpp as the differential test's reference)
add_executable(bench_polytope bench_polytope.cpp ${PROJECT_SOURCE_DIR}/tests/cpp/ReferencePolytope.cpp)
target_link_libraries(bench_polytope PRIVATE cablenav::problem)
