// Cash–Karp embedded Runge–Kutta 5(4) (thesis 3.1.1, coefficients Appendix B; Cash & Karp 1990)
// and the step-doubling error control of 3.1.1 (full step vs two half steps, step size by (3.3)).
// Note: the thesis' Appendix B labels the 37/378… weights "fourth order"; they are the fifth-order
// solution (Cash & Karp 1990; the order is measured in tests/motion/test_cash_karp.cpp).
#pragma once
#include <Eigen/Core>
#include <functional>

namespace sl::motion {

using OdeVec = Eigen::VectorXd;
using OdeRhs = std::function<OdeVec(double t, const OdeVec& y)>;
// Applied to every stage result that becomes a state (e.g. re-normalise a quaternion).
using OdeFixup = std::function<void(OdeVec& y)>;

struct CashKarpStep {
  OdeVec y5;   // fifth-order solution (weights 37/378, 0, 250/621, 125/594, 0, 512/1771)
  OdeVec y4;   // embedded fourth-order solution (2825/27648, …, 1/4)
  OdeVec err() const { return y5 - y4; }
};

// One Cash–Karp step of size dt from (t, y): six evaluations of f.
CashKarpStep cash_karp_step(const OdeRhs& f, double t, const OdeVec& y, double dt);

enum class ErrorControl {
  step_doubling,  // thesis 3.1.1: compare one step of dt with two of dt/2 (18 evaluations)
  embedded        // Cash–Karp's own 5(4) difference (6 evaluations)
};

struct AdaptiveOptions {
  double tol_abs = 1e-9;     // per-component absolute tolerance (units of y)
  double tol_rel = 1e-9;     // relative to |y|
  double safety = 0.9;
  double max_grow = 4.0;     // bound on dt_next / dt
  double max_shrink = 0.1;   // bound on dt_retry / dt
  double dt_min = 1e-12;     // s; below this the step is accepted anyway (reported)
  double dt_max = 1e30;      // s
  int max_rejects = 60;
  ErrorControl control = ErrorControl::step_doubling;
  // Optional per-component weights of the error (0 excludes a component, e.g. a quaternion
  // component that is renormalised). Empty: all ones.
  OdeVec weights;
};

struct AdaptiveReport {
  double dt_taken = 0.0;   // s
  double dt_next = 0.0;    // s, suggested by (3.3)
  double err_norm = 0.0;   // scaled error of the accepted step (<= 1 unless dt hit dt_min)
  int rejects = 0;
  int evaluations = 0;
};

// Scaled max-norm of an error estimate: max_i w_i |e_i| / (tol_abs + tol_rel max(|y0_i|, |y1_i|)).
double scaled_error(const OdeVec& e, const OdeVec& y0, const OdeVec& y1, const AdaptiveOptions& o);

// One accepted adaptive step from (t, y), trying dt_try first and shrinking by (3.3) until the
// error estimate meets the tolerance. y is overwritten with the accepted solution (the two half
// steps for step doubling, as the thesis returns), t is advanced.
AdaptiveReport adaptive_step(const OdeRhs& f, double& t, OdeVec& y, double dt_try,
                             const AdaptiveOptions& o, const OdeFixup& fixup = {});

// Integrate from t0 to t1 with adaptive steps; returns the number of accepted steps.
int integrate_adaptive(const OdeRhs& f, double t0, double t1, OdeVec& y, double dt0,
                       const AdaptiveOptions& o, const OdeFixup& fixup = {});

}  // namespace sl::motion
