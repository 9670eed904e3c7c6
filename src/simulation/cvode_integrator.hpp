#pragma once
// SUNDIALS CVODE (BDF, Newton, dense linear solver) behind an interface with no
// SUNDIALS types. libSimTKmath exports its own copy of an old SUNDIALS N_Vector API
// (N_VNew_Serial and friends); to keep the two apart, the real SUNDIALS is linked
// statically into the shared library antservo_cvode with every SUNDIALS symbol
// hidden (-Wl,--exclude-libs,ALL), and only this interface is exported.
#include <memory>
#include <string>
#include <vector>

#define ANTSERVO_CVODE_API __attribute__((visibility("default")))

namespace antservo::simulation {

/// y' = f(t, y) with optional root functions g(t, y) whose sign changes are located.
class ANTSERVO_CVODE_API OdeSystem {
 public:
  virtual ~OdeSystem();
  virtual int size() const = 0;
  /// Returns 0 on success, > 0 for a recoverable failure (CVODE retries a smaller step), < 0 to stop.
  virtual int derivative(double t, const double* y, double* ydot) = 0;
  virtual int root_count() const { return 0; }
  virtual int roots(double t, const double* y, double* g) { return 0; }
};

/// The dense LU behind CVODE's Newton iteration (both: partial pivoting, one
/// factorization per Jacobian update, one pair of triangular solves per iteration).
enum class DenseSolver {
  Eigen,     ///< Eigen::PartialPivLU wrapped as a SUNLinearSolver (vectorized; the default)
  Sundials,  ///< SUNLinSol_Dense
};
ANTSERVO_CVODE_API const char* to_string(DenseSolver d);

struct CvodeOptions {
  double relative_tolerance = 1e-7;
  std::vector<double> absolute_tolerance;  ///< one per state (required)
  double max_step = 0.0;                   ///< 0: no limit
  double initial_step = 0.0;               ///< 0: CVODE's choice
  long max_steps_per_call = 200000;
  long jacobian_interval = 51;  ///< steps between Jacobian evaluations (CVODE's default)
  DenseSolver dense_solver = DenseSolver::Eigen;
};

/// Totals over the whole run, restarts included; rhs_evaluations counts the
/// finite-difference Jacobian columns too.
struct CvodeStatistics {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, error_test_failures = 0;
  long nonlinear_iterations = 0, nonlinear_failures = 0, root_evaluations = 0, roots_found = 0;
  double last_step = 0.0;
};

class ANTSERVO_CVODE_API CvodeIntegrator {
 public:
  CvodeIntegrator(OdeSystem& system, double t0, const double* y0, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  enum class Status { Reached, Root, StepLimit, Failed };
  /// Advances towards t_out; on return `t` and `y` hold where it stopped: t_out,
  /// a located root (roots_found() says which, +1/-1 direction), the point after
  /// max_steps_per_call steps (StepLimit: call again to go on), or the failure point.
  Status advance(double t_out, double& t, double* y);
  const std::vector<int>& roots_found() const;
  /// Restarts after a discontinuity at (t, y) (e.g. a contact change).
  void reinitialize(double t, const double* y);
  CvodeStatistics statistics() const;
  const std::string& last_error() const;  ///< CVODE's message and flag after Status::Failed

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace antservo::simulation
