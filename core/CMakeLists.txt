# libfamvr_core: the physics of docs/model.md. No file or console I/O here.
add_library(famvr_core
  fit_curve.cpp
  bundle_units.cpp
  actuator.cpp
  pressure_inversion.cpp
  recruitment.cpp
  switching_rule.cpp
  controller_model.cpp
  simulator.cpp
  simulator_fluid.cpp
  simulator_adaptive.cpp
  valve_integrator.cpp
  fluid_valve.cpp
  static_hold.cpp
  adaptive_estimator.cpp
)
target_include_directories(famvr_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# ceres/jet.h (automatic differentiation of the templated force model) and Eigen.
target_link_libraries(famvr_core PUBLIC Ceres::ceres Eigen3::Eigen)
