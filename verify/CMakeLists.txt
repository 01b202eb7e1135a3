add_library(rlfj_verify check_result.cc controller_checks.cc eigenvalues.cc flow_rates.cc gain_analysis.cc gain_tuning.cc model_checks.cc
  ofb_lyapunov.cc
  stability_margin.cc
  trajectory_points.cc)
target_include_directories(rlfj_verify PUBLIC ${RLFJ_SOURCE_ROOT})
# LAPACK's dgeevx (balancing, eigenvalue condition numbers) through LAPACKE.
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
target_link_libraries(rlfj_verify PUBLIC rlfj_runtime rlfj_sim PRIVATE fmt::fmt Eigen3::Eigen PkgConfig::LAPACKE)
