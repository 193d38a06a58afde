# libskein_mpi: the MPI transport (Boost.MPI over Open MPI), with SKEIN_WITH_MPI.
skein_add_library(skein_mpi EXPORT_NAME mpi
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/mpi_transport.cpp)
target_link_libraries(skein_mpi
  PUBLIC skein_framework
  PRIVATE Boost::mpi MPI::MPI_CXX)
