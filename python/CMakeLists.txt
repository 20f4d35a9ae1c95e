# The Python module cablenav._core (nanobind), built by scikit-build-core from pyproject.toml, or by hand with
#   cmake -S . -B build/py -DCABLENAV_BUILD_PYTHON=ON -DPython_EXECUTABLE=.venv/bin/python
# Everything installed here is in the component "python" (the only one the wheel takes).

find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)

# nanobind's CMake package lives inside its Python package: ask the interpreter we build for
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE
  OUTPUT_VARIABLE nanobind_ROOT
  RESULT_VARIABLE nanobind_dir_result)
if(NOT nanobind_dir_result EQUAL 0)
  message(FATAL_ERROR "cablenav: nanobind not found for ${Python_EXECUTABLE} (pip install nanobind)")
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core
  NB_STATIC          # libnanobind linked in: one self-contained extension
  STABLE_ABI         # abi3 where the interpreter allows it (Python >= 3.12); ignored otherwise
  src/module.cpp
  src/convert.cpp
  src/errors.cpp
  src/model.cpp
  src/manifold.cpp
  src/planning.cpp
  src/problem.cpp
  src/benchmark.cpp
  src/corridor.cpp
  src/collision.cpp
  src/certify.cpp
  ${PROJECT_SOURCE_DIR}/benchmarks/ConstraintTiming.cpp)
target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
target_link_libraries(_core PRIVATE cablenav::problem)

install(TARGETS _core LIBRARY DESTINATION cablenav COMPONENT python)

# The stub _core.pyi is generated from the built module at build time (never written by hand) and installed
# beside it. stubgen imports the module as the top-level "_core" from the build directory.
nanobind_add_stub(_core_stub
  MODULE _core
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:_core>
  DEPENDS _core)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION cablenav COMPONENT python)
