# studies/distributed: the MPI session and the dynamic work queue over ranks (issue 9).
# May use the standard library, OpenMP, MPI and base/ (InputError); nothing else of famvr.
add_library(famvr_distributed
  mpi_session.cpp
  work_queue.cpp
)
target_include_directories(famvr_distributed PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(famvr_distributed PUBLIC famvr_base OpenMP::OpenMP_CXX)
if(FAMVR_WITH_MPI)
  target_link_libraries(famvr_distributed PUBLIC MPI::MPI_CXX)
  target_compile_definitions(famvr_distributed PRIVATE FAMVR_HAVE_MPI=1)
endif()
