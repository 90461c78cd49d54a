# pybind11 module taskwrench._core, one source file per C++ area.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG REQUIRED)

pybind11_add_module(_core MODULE
  module.cpp
  bind_errors.cpp
  bind_contact.cpp
  bind_coverage.cpp
  bind_gws.cpp
  bind_batch.cpp
  bind_model.cpp
  bind_planner.cpp
  bind_preshapes.cpp
  bind_sim.cpp
  bind_execution.cpp
  bind_protocol.cpp
  bind_coverage_protocol.cpp
  bind_tolerances.cpp
)
target_link_libraries(_core PRIVATE taskwrench::core taskwrench::planner)
target_link_libraries(_core PRIVATE taskwrench::sim)  # bind_sim.cpp: demonstrations
target_link_libraries(_core PRIVATE taskwrench::execution)  # bind_execution.cpp: Table 1 in simulation
target_compile_definitions(_core PRIVATE TASKWRENCH_VERSION="${PROJECT_VERSION}")
install(TARGETS _core LIBRARY DESTINATION taskwrench)
