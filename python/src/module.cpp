/// \file
/// The private module cablenav._core (nanobind), re-exported by cablenav/__init__.py. Each binding file
/// python/src/<area>.cpp binds the C++ API of one area under Python names (snake_case, numpy arrays for Eigen types)
/// in `void cablenav::python::bind_<area>(nanobind::module_ &m)`.

#include <nanobind/nanobind.h>

/// The binding files, in registration order; adding one is one line here (and its file in python/CMakeLists.txt).
#define CABLENAV_PYTHON_BINDINGS(X)                                                                                    \
    X(errors)    /* errors.cpp: InputError, ProblemFileError, OMPL's console */                                        \
    X(model)     /* model.cpp: poses, HexapodModel, evaluate_poses */                                                  \
    X(manifold)  /* manifold.cpp: Constraint */                                                                        \
    X(planning)  /* planning.cpp: the continuation planner's charts */                                                 \
    X(problem)   /* problem.cpp: problem files, verification, PlanningContext, solve */                                \
    X(benchmark) /* benchmark.cpp: run_benchmark, version */                                                    \
    X(corridor)  /* corridor.cpp: det_j_certificate, widest_corridor */                                         \
    X(collision) /* collision.cpp: geometry of a problem, collision queries for the 3-D view */                 \
    X(certify)   /* certify.cpp: certify_path */

namespace cablenav::python
{
#define CABLENAV_PYTHON_DECLARE(area) void bind_##area(nanobind::module_ &m);
    CABLENAV_PYTHON_BINDINGS(CABLENAV_PYTHON_DECLARE)
#undef CABLENAV_PYTHON_DECLARE
}  // namespace cablenav::python

NB_MODULE(_core, m)
{
    m.doc() = "cablenav's C++ core (private: use the cablenav package).";
#define CABLENAV_PYTHON_CALL(area) cablenav::python::bind_##area(m);
    CABLENAV_PYTHON_BINDINGS(CABLENAV_PYTHON_CALL)
#undef CABLENAV_PYTHON_CALL
}
