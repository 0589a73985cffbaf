# studies/maps: static studies of the force model (no simulation): local
# sensitivities (E29-E38), the transition map and Table 2, the control map and
# the force-strain space (docs/model.md sections 8, 9). May use core/ only.
add_library(famvr_maps
  sensitivity.cpp
  transition_map.cpp
  control_map.cpp
  force_strain.cpp
)
target_link_libraries(famvr_maps PUBLIC famvr_core)
