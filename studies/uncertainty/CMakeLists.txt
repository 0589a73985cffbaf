# studies/uncertainty: the fit's uncertainty propagated to chatter (issue 15, MODEL.md
# sections 14-15, X11, X17-X19): static transition risk, the robust c_SF over drawn plants
# (through the sweep engine and tune-csf), and the planning of lab characterizations.
# May use sweep/, tuning/, fitting/, io/, distributed/, common/ and core/.
#
# The `fit` distribution (X11) lives with the rest of the sampling layer in studies/sampling/
# but is built here as its own small library (the sampling room's CMakeLists belongs to the
# global-sensitivity work, issue 14).
add_library(famvr_fit_distribution ../sampling/fit_distribution.cpp)
target_include_directories(famvr_fit_distribution PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_fit_distribution PUBLIC famvr_io Eigen3::Eigen Boost::boost OpenMP::OpenMP_CXX)

add_library(famvr_uncertainty
  transition_risk.cpp
  robust_csf.cpp
  characterization_plan.cpp
)
target_link_libraries(famvr_uncertainty PUBLIC famvr_fit_distribution famvr_tuning famvr_fitting)
