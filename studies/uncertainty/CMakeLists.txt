# studies/uncertainty: the fit's uncertainty propagated to chatter (issue 15, docs/model.md
# sections 14-15, X11, X17-X19): static transition risk, the robust c_SF over drawn plants
# (through the sweep engine and tune-csf), and the planning of lab characterizations.
# May use sweep/, tuning/, fitting/, io/, distributed/, common/ and core/.
add_library(famvr_uncertainty
  transition_risk.cpp
  robust_csf.cpp
  characterization_plan.cpp
)
target_link_libraries(famvr_uncertainty PUBLIC famvr_sampling famvr_tuning famvr_fitting)
