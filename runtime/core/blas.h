// The BLAS/LAPACK that this process loaded (Eigen's large products and factorisations and
// Ipopt's MUMPS call it), and the one-thread rule: runs go in parallel as processes, so each
// process keeps BLAS to one thread and its results deterministic.
#pragma once

#include <string>

namespace srl::runtime {

/// The loaded libblas.so.3 as its real file (Debian's alternatives link resolved), followed by
/// OpenBLAS's own configuration string when it is OpenBLAS, e.g.
/// "/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3 (OpenBLAS 0.3.21 ... Haswell ...)".
std::string LoadedBlas();

/// Sets OpenBLAS (when it is the loaded BLAS) to one thread. Runs at start-up in every srl
/// program; callable again at no cost.
void UseOneBlasThread();

}  // namespace srl::runtime
