cmake_minimum_required(VERSION 3.18)
project(cablenav VERSION 0.1.0 LANGUAGES CXX)

option(CABLENAV_BUILD_TESTS "Build the C++ tests" ON)
option(CABLENAV_BUILD_PYTHON "Build the Python module cablenav._core" OFF)
option(CABLENAV_BUILD_BENCHMARKS "Build the benchmark executables" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
# Debian's libompl is built against Eigen 3.3, cablenav against Eigen 3.4: the template instances (PartialPivLU,
# ColPivHouseholderQR, ... of MatrixXd) that our static libraries define must not be exported from our executables
# and modules, or libompl's calls bind to them (another layout: heap corruption in BIT*'s informed sampler)
add_link_options(-Wl,--exclude-libs,ALL)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS program_options)

# Debian's OMPL 1.5.2 config exports variables, not a target: wrap it once here.
find_package(ompl REQUIRED)
add_library(cablenav_ompl INTERFACE)
target_include_directories(cablenav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cablenav_ompl INTERFACE ${OMPL_LIBRARIES} Eigen3::Eigen)
add_library(cablenav::ompl ALIAS cablenav_ompl)

# model: Eigen only
add_library(cablenav_model
  src/model/Pose.cpp
  src/model/WrenchEllipsoid.cpp
  src/model/HexapodModel.cpp
  src/model/Feasibility.cpp
  src/model/Evaluate.cpp
  src/model/SphereTask.cpp
  src/model/PoseCost.cpp
  src/model/ArbKinematics.cpp
  src/model/DetJCertificate.cpp
  src/model/SegmentCertifier.cpp)
target_include_directories(cablenav_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cablenav_model PUBLIC Eigen3::Eigen)
# Arb (Debian libflint-arb-dev): ball arithmetic for the rigorous enclosures (ArbKinematics, DetJCertificate)
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_library(FLINT_LIBRARY NAMES flint REQUIRED)
target_link_libraries(cablenav_model PUBLIC ${ARB_LIBRARY} ${FLINT_LIBRARY})
add_library(cablenav::model ALIAS cablenav_model)

# collision: FCL distance queries and conservative advancement for obstacles, cables and the platform body; assimp
# reads meshes
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
add_library(cablenav_collision
  src/collision/TriangleMesh.cpp
  src/collision/Shape.cpp
  src/collision/CollisionChecker.cpp)
target_link_libraries(cablenav_collision PUBLIC cablenav_model PRIVATE fcl assimp::assimp)
add_library(cablenav::collision ALIAS cablenav_collision)

# manifold: the navigation constraints (OMPL base), motion constraints, pose-space motion checks
add_library(cablenav_manifold
  src/manifold/MotionMap.cpp
  src/manifold/NavigationConstraint.cpp
  src/manifold/FullNavigationConstraint.cpp
  src/manifold/Factory.cpp
  src/manifold/PoseMotionChecker.cpp
  src/manifold/StateCoordinates.cpp
  src/manifold/ConstrainedSpaces.cpp
  src/manifold/NavigationValidityChecker.cpp
  src/manifold/StagedMotionValidator.cpp
  src/manifold/PoseSpaceMotionValidator.cpp
  src/manifold/CollisionMotion.cpp
  src/manifold/MotionCoordinateProjection.cpp)
target_link_libraries(cablenav_manifold PUBLIC cablenav_model cablenav_collision cablenav::ompl)
add_library(cablenav::manifold ALIAS cablenav_manifold)

# planning: the continuation planner (A*, GBF) on OMPL's atlas, its polytopes
add_library(cablenav_planning
  src/planning/ChartGrid.cpp
  src/planning/Polytope.cpp
  src/planning/ContinuationPlanner.cpp
  src/planning/LazyConfirmationPlanner.cpp
  src/planning/PlannerWrapper.cpp)
target_link_libraries(cablenav_planning PUBLIC cablenav_manifold)
add_library(cablenav::planning ALIAS cablenav_planning)

# problem: problem files, and (from the manifold issue on) setups and verification
add_library(cablenav_problem
  src/problem/ProblemFile.cpp
  src/problem/GeometryKeys.cpp
  src/problem/PlannerRegistry.cpp
  src/problem/Parameters.cpp
  src/problem/TaskSpace.cpp
  src/problem/Query.cpp
  src/problem/PlanningContext.cpp
  src/problem/RememberingCost.cpp
  src/problem/PathVerifier.cpp
  src/problem/Planning.cpp
  src/problem/Benchmark.cpp
  src/problem/PrecheckedPlanner.cpp
  src/problem/Corridor.cpp
  src/problem/BenchmarkLog.cpp
  src/problem/RunWatchdog.cpp
  src/problem/ParameterCheck.cpp
  src/problem/TextCheck.cpp)
target_compile_definitions(cablenav_problem PRIVATE CABLENAV_VERSION="${PROJECT_VERSION}")
target_link_libraries(cablenav_problem PUBLIC cablenav_planning cablenav_collision PRIVATE Boost::program_options)
add_library(cablenav::problem ALIAS cablenav_problem)

set(CABLENAV_LIBRARIES cablenav_model cablenav_collision cablenav_manifold cablenav_planning cablenav_problem)

include(GNUInstallDirs)
if(CABLENAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(CABLENAV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CABLENAV_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
foreach(t model collision manifold planning problem ompl)
  set_target_properties(cablenav_${t} PROPERTIES EXPORT_NAME ${t})
endforeach()
install(TARGETS ${CABLENAV_LIBRARIES} cablenav_ompl EXPORT cablenavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cablenav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cablenavTargets NAMESPACE cablenav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablenav)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cablenavConfig.cmake.in
  "@PACKAGE_INIT@\ninclude(CMakeFindDependencyMacro)\nfind_dependency(Eigen3)\nfind_dependency(fcl)\nfind_dependency(assimp)\nfind_dependency(Boost COMPONENTS program_options)\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/cablenavTargets.cmake\")\n")
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/cablenavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cablenavConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablenav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cablenavConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cablenavConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cablenavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablenav)
