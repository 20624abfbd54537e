# filtersynth::ipopt_logdet -- the log-det barrier back-end: Ipopt centerings, CHOLMOD/Eigen
# factorisations of the barrier Hessian, the Nesterov-Todd primal-dual endgame.
# The Schur complement's Gram product and Cholesky factor go to the system BLAS/LAPACK
# (src/dense_blas.hpp).
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
filtersynth_library(ipopt_logdet
  SOURCES src/ipopt_logdet_solver.cpp src/barrier.cpp src/primal_dual.cpp src/scaling.cpp
          src/ipopt_centering.cpp src/dense_blas.cpp src/hub_form.cpp
  PUBLIC filtersynth::lmi
  PRIVATE PkgConfig::IPOPT CHOLMOD::CHOLMOD LAPACK::LAPACK BLAS::BLAS)
# The back-end runs on one thread of its own (BLAS may use more): Eigen's OpenMP GEMM split even
# 60 x 60 products across threads, and on the 2-core CI machine the team start-up and spin-waits
# made random_sdp_200_60 2.5x slower than one thread; since stop 26 no OpenMP at all (barrier.cpp,
# add_hessian). The definition keeps Eigen serial should -fopenmp come in with another target.
target_compile_definitions(filtersynth_ipopt_logdet PRIVATE EIGEN_DONT_PARALLELIZE)
# The certificate's compensated sums (LogDetBarrier::accurate_dual) need every product rounded
# on its own: a compiler allowed to fuse sum + a * b into one fma (GCC's default contraction,
# once FMA instructions are enabled) would break TwoSum's error term.
set_source_files_properties(src/barrier.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
