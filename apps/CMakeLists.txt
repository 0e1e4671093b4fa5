add_executable(ird_cli ird/main.cpp ird/command_support.cpp ird/environment_commands.cpp ird/inference_commands.cpp ird/studio_command.cpp ird/defaults_command.cpp
                       ird/analyze_command.cpp ird/study_command.cpp ird/mpi_ranks.cpp)
set_target_properties(ird_cli PROPERTIES OUTPUT_NAME ird)
# Under mpirun, the ranks of the run (ird/mpi_ranks.cpp); without MPI, one process. Linked
# first: Debian's sequential MUMPS (under Ipopt) exports stub MPI_Comm_rank and friends, and the
# first library that defines a symbol wins.
target_compile_definitions(ird_cli PRIVATE IRD_HAVE_MPI=${IRD_HAVE_MPI})
if(IRD_HAVE_MPI)
  target_link_libraries(ird_cli PRIVATE MPI::MPI_CXX)
endif()
# The CLI reads world files of every built-in kind (ird::domains) and serves the studio.
target_link_libraries(ird_cli PRIVATE ird_core ird_domains ird_studio CLI11::CLI11 ird_warnings)
