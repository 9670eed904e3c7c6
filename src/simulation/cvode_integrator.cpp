#include "simulation/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace antservo::simulation {

OdeSystem::~OdeSystem() = default;

namespace {

/// A dense direct SUNLinearSolver over Eigen's LU with partial (row) pivoting: the
/// algorithm of SUNDIALS' own dense solver (SUNLinSol_Dense: getrf, then getrs on each
/// Newton residual), with Eigen's vectorized kernels. CVODE hands setup() its Newton
/// matrix I - gamma J in a SUNDenseMatrix (column-major) and solve() one residual per
/// Newton iteration. A zero or non-finite pivot reports SUNLS_LUFACT_FAIL, a
/// recoverable failure after which CVODE retries with a smaller step, as SUNDIALS'
/// solver does.
struct EigenDenseSolver {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  long last_flag = 0;

  static EigenDenseSolver& of(SUNLinearSolver S) { return *static_cast<EigenDenseSolver*>(S->content); }
  static SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver S) {
    of(S).last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
  }
  static int setup(SUNLinearSolver S, SUNMatrix A) {
    EigenDenseSolver& self = of(S);
    const auto n = static_cast<Eigen::Index>(SM_ROWS_D(A));
    self.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SM_DATA_D(A), n, n));
    const auto d = self.lu.matrixLU().diagonal();
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(std::abs(d(i)) > 0.0) || !std::isfinite(d(i))) return static_cast<int>(self.last_flag = SUNLS_LUFACT_FAIL);
    return static_cast<int>(self.last_flag = SUNLS_SUCCESS);
  }
  static int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    EigenDenseSolver& self = of(S);
    const Eigen::Index n = self.lu.rows();
    Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), n);
    xv = self.lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), n));
    return static_cast<int>(self.last_flag = SUNLS_SUCCESS);
  }
  static sunindextype last(SUNLinearSolver S) { return of(S).last_flag; }
  static int free(SUNLinearSolver S) {
    if (!S) return SUNLS_SUCCESS;
    delete static_cast<EigenDenseSolver*>(S->content);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }
  static SUNLinearSolver create(SUNContext ctx) {
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) throw std::runtime_error("SUNLinSolNewEmpty failed");
    S->content = new EigenDenseSolver();
    S->ops->gettype = &type;
    S->ops->getid = &id;
    S->ops->initialize = &initialize;
    S->ops->setup = &setup;
    S->ops->solve = &solve;
    S->ops->lastflag = &last;
    S->ops->free = &EigenDenseSolver::free;
    return S;
  }
};

}  // namespace

const char* to_string(DenseSolver d) { return d == DenseSolver::Eigen ? "eigen" : "sundials"; }

struct CvodeIntegrator::Impl {
  OdeSystem& sys;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  std::vector<int> roots;
  std::string error;
  CvodeStatistics before_restarts;  // CVodeReInit zeroes CVODE's counters: keep the totals
  explicit Impl(OdeSystem& s) : sys(s) {}
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (atol) N_VDestroy(atol);
    if (ctx) SUNContext_Free(&ctx);
  }
  static int rhs(realtype t, N_Vector yv, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    return self->sys.derivative(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydot));
  }
  static int root(realtype t, N_Vector yv, realtype* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    return self->sys.roots(t, N_VGetArrayPointer(yv), g);
  }
  static void on_error(int code, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<Impl*>(data);
    self->error = std::string(module) + "/" + function + " (flag " + std::to_string(code) + "): " + msg;
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE setup failed in ") + what + " (flag " + std::to_string(flag) + ")");
}
}  // namespace

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, double t0, const double* y0, const CvodeOptions& o)
    : impl_(std::make_unique<Impl>(system)) {
  const int n = system.size();
  if (static_cast<int>(o.absolute_tolerance.size()) != n)
    throw std::invalid_argument("CvodeIntegrator: one absolute tolerance per state is required");
  Impl& m = *impl_;
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.ctx);
  m.atol = N_VNew_Serial(n, m.ctx);
  for (int i = 0; i < n; ++i) {
    NV_Ith_S(m.y, i) = y0[i];
    NV_Ith_S(m.atol, i) = o.absolute_tolerance[static_cast<std::size_t>(i)];
  }
  m.mem = CVodeCreate(CV_BDF, m.ctx);
  if (!m.mem) throw std::runtime_error("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(m.mem, &Impl::on_error, &m), "CVodeSetErrHandlerFn");
  check(CVodeInit(m.mem, &Impl::rhs, t0, m.y), "CVodeInit");
  check(CVodeSVtolerances(m.mem, o.relative_tolerance, m.atol), "CVodeSVtolerances");
  check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  m.A = SUNDenseMatrix(n, n, m.ctx);
  m.LS = o.dense_solver == DenseSolver::Eigen ? EigenDenseSolver::create(m.ctx) : SUNLinSol_Dense(m.y, m.A, m.ctx);
  check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(m.mem, o.max_steps_per_call), "CVodeSetMaxNumSteps");
  check(CVodeSetJacEvalFrequency(m.mem, o.jacobian_interval), "CVodeSetJacEvalFrequency");
  if (o.max_step > 0) check(CVodeSetMaxStep(m.mem, o.max_step), "CVodeSetMaxStep");
  if (o.initial_step > 0) check(CVodeSetInitStep(m.mem, o.initial_step), "CVodeSetInitStep");
  if (system.root_count() > 0) {
    check(CVodeRootInit(m.mem, system.root_count(), &Impl::root), "CVodeRootInit");
    m.roots.assign(static_cast<std::size_t>(system.root_count()), 0);
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

CvodeIntegrator::Status CvodeIntegrator::advance(double t_out, double& t, double* y) {
  Impl& m = *impl_;
  realtype tr = t;
  const int flag = CVode(m.mem, t_out, m.y, &tr, CV_NORMAL);
  t = tr;
  const int n = impl_->sys.size();
  for (int i = 0; i < n; ++i) y[i] = NV_Ith_S(m.y, i);
  if (flag == CV_ROOT_RETURN) {
    CVodeGetRootInfo(m.mem, m.roots.data());
    return Status::Root;
  }
  if (flag == CV_TOO_MUCH_WORK) {  // max_steps_per_call taken: the caller checks its budget and goes on
    m.error.clear();
    return Status::StepLimit;
  }
  if (flag < 0) {
    if (m.error.empty()) m.error = "CVode returned flag " + std::to_string(flag);
    return Status::Failed;
  }
  return Status::Reached;
}

const std::vector<int>& CvodeIntegrator::roots_found() const { return impl_->roots; }

void CvodeIntegrator::reinitialize(double t, const double* y) {
  Impl& m = *impl_;
  m.before_restarts = statistics();
  for (int i = 0; i < impl_->sys.size(); ++i) NV_Ith_S(m.y, i) = y[i];
  check(CVodeReInit(m.mem, t, m.y), "CVodeReInit");
}

CvodeStatistics CvodeIntegrator::statistics() const {
  const Impl& m = *impl_;
  CvodeStatistics s;
  CVodeGetNumSteps(m.mem, &s.steps);
  CVodeGetNumRhsEvals(m.mem, &s.rhs_evaluations);
  long ls_rhs = 0;
  CVodeGetNumLinRhsEvals(m.mem, &ls_rhs);  // finite-difference Jacobian columns
  s.rhs_evaluations += ls_rhs;
  CVodeGetNumJacEvals(m.mem, &s.jacobian_evaluations);
  CVodeGetNumErrTestFails(m.mem, &s.error_test_failures);
  CVodeGetNumNonlinSolvIters(m.mem, &s.nonlinear_iterations);
  CVodeGetNumNonlinSolvConvFails(m.mem, &s.nonlinear_failures);
  CVodeGetNumGEvals(m.mem, &s.root_evaluations);
  realtype h = 0;
  CVodeGetLastStep(m.mem, &h);
  s.last_step = h;
  const CvodeStatistics& b = m.before_restarts;
  s.steps += b.steps;
  s.rhs_evaluations += b.rhs_evaluations;
  s.jacobian_evaluations += b.jacobian_evaluations;
  s.error_test_failures += b.error_test_failures;
  s.nonlinear_iterations += b.nonlinear_iterations;
  s.nonlinear_failures += b.nonlinear_failures;
  s.root_evaluations += b.root_evaluations;
  return s;
}

const std::string& CvodeIntegrator::last_error() const { return impl_->error; }

}  // namespace antservo::simulation
