# libfamvr_fitting: F_fit / eps_fit from characterization data with Ceres (issue 3),
# the characterization CSV reader, and synthetic characterization data. May use base/ and core/.
set(CMAKE_UNITY_BUILD ${FAMVR_UNITY_BUILD})  # batches of sources (top-level CMakeLists.txt)
add_library(famvr_fitting
  quantiles.cpp
  characterization_csv.cpp
  recording_csv.cpp
  plant_identification.cpp
  synthetic_characterization.cpp
  actuator_fit.cpp
  compression_fit.cpp
)
target_link_libraries(famvr_fitting PUBLIC famvr_base famvr_core Ceres::ceres Eigen3::Eigen)
