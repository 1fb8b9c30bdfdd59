# Third-party libraries, all from Debian 12 packages (see scripts/setup).
# Each is linked only by the one module whose job it is.
find_package(PkgConfig REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Eigen's large products and factorisations through the system BLAS/LAPACK. Debian's
# alternatives point libblas.so.3/liblapack.so.3 at OpenBLAS when it is installed (scripts/setup
# installs it), at the reference build otherwise; Ipopt's MUMPS loads the same library.
# Every file that includes Eigen must see the same definitions, so they travel with srl_eigen.
option(SRL_EIGEN_BLAS "Eigen calls the system BLAS/LAPACK for large operations" ON)
add_library(srl_eigen INTERFACE)
target_link_libraries(srl_eigen INTERFACE Eigen3::Eigen)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12's intrinsics headers warn on their own text once inlined (gcc12_intrinsics.h).
  target_compile_options(srl_eigen INTERFACE
                         "SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/gcc12_intrinsics.h")
endif()
if(SRL_EIGEN_BLAS)
  # The generic libblas/liblapack, the same files Ipopt's MUMPS links: one BLAS in the process.
  set(BLA_VENDOR Generic)
  find_package(BLAS REQUIRED)
  find_package(LAPACK REQUIRED)
  pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
  target_compile_definitions(srl_eigen INTERFACE EIGEN_USE_BLAS EIGEN_USE_LAPACKE)
  target_link_libraries(srl_eigen INTERFACE PkgConfig::LAPACKE ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
endif()

# Ipopt 3.11 has no CMake config; its .pc file carries the mandatory -DHAVE_CSTDDEF.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# SUNDIALS ships a CMake config; libsundials_cvode contains the serial vector and dense solver.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# Double-precision Bullet: the define and the libraries must come from the same .pc file.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

if(SRL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SRL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
