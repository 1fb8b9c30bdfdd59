# Third-party libraries, all from Debian 12 packages (see scripts/setup).
# Each is linked only by the one module whose job it is.
find_package(PkgConfig REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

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
