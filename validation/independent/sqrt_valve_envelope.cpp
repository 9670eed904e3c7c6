// validation/independent/sqrt_valve_envelope.cpp: the independent reference of
// tests/studies/test_envelope.cpp (Envelope.TheSqrtValveAlone...), written for issue 20
// from ../shared/spec and the docs only (no antservo code). Not part of the build:
//   g++ -O2 -I/usr/include/eigen3 -o ref sqrt_valve_envelope.cpp && ./ref m=40
// (m=40: the RK4 steps per 5 ms sample; 'extra' adds the no-limit, perturbation and
// 64-m checks). Measured: own linearization 1 % at 0.03208, 5 % at 0.1225 deg/s;
// report model 0.03647 / 0.1245; step halving moves them below 1e-4.

// Independent reference: 70-m elevation rate loop, sqrt-orifice critically lapped valve
// vs two linear models. Written from linear-model.md / nonlinear-model.md / docs only.
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <vector>
#include <string>
#include <functional>
using namespace Eigen;
using std::vector;

// ---------------- parameters ----------------
struct Par {
  // Table 5 / models/dsn70m-elevation.yaml (ft-lb-s^2 -> kg m^2)
  double ftlbs2 = 0.3048 * 4.4482216152605;  // 1 ft-lbf-s^2 in kg m^2 = 1.3558179...
  double JB = 0.1066, Jm = 0.6640, JA1 = 0.0145, JA2 = 0.1330;
  vector<double> r = {1.1746, 0.2383, 0.0433, 0.0812, 0.0121};
  vector<double> w = {14.7910, 17.6930, 20.2760, 21.8340, 25.6290};
  double wG = 59.1247, wm = 9.5940, wA1 = 67.8258, wA2 = 32.0237;
  double DC_report = 1.2;
  double Kr = 2302.0, Z1 = 7.1, P1 = 81.0, Z2 = 2.2, P2 = 0.12;
  double N = 28700.0;
  // drive (docs/nonlinear-machine.md, checked against --describe)
  double psi = 6894.757293168;
  double PS = 2300, PR = 50;           // psig
  double V = 3.0e-5;                    // m^3/rad total
  double wmax_axis_degs = 0.25;         // no-load rate at rated current
  double i_rated = 10e-3, i_limit = 10e-3;  // A
  double w_cal = 2.0;                   // motor rad/s calibration rate
  // derived
  double dP, C, Cl, CL, Kv, Kq, wmax, ke_cal;
  void derive() {
    dP = (PS - PR) * psi;
    double Jm_si = Jm * ftlbs2;
    C = V * V / (Jm_si * wm * wm);
    Cl = 2 * C;
    wmax = wmax_axis_degs * M_PI / 180.0 * N;
    double Qnl = V * wmax;
    Kv = Qnl / (i_rated * std::sqrt(dP / 2));
    Kq = Kv * std::sqrt(dP / 2);             // = Qnl / i_rated
    // edge slope at calibration rate (P_L = 0): i_c = V w_cal / Kq ; ke = Kv i_c / (2 sqrt(dP/2))
    double ic = V * w_cal / Kq;
    ke_cal = Kv * ic / (2 * std::sqrt(dP / 2));
    CL = DC_report * C - ke_cal / 2;
  }
};

// closed-loop F (21x21), input column G for r (tach units), per linear-model.md
struct Lin { MatrixXd F; VectorXd G; int n; };
Lin build(const Par& p, double DC) {
  const int Nm = (int)p.r.size();
  const int n = 2 * Nm + 9, M = n; // 0-based index of xM = n, xM+1 = n+1
  MatrixXd F = MatrixXd::Zero(n + 2, n + 2);
  double JB = p.JB, Jm = p.Jm, JA1 = p.JA1, JA2 = p.JA2;  // ratios only: ft-lb-s^2 ok
  double KG = p.wG * p.wG * JB;
  double KA1 = p.wA1 * p.wA1 * JA1, KA2 = p.wA2 * p.wA2 * JA2;
  vector<double> J(Nm), K(Nm);
  double sumK = 0;
  for (int i = 0; i < Nm; i++) { J[i] = p.r[i] * JB; K[i] = p.w[i] * p.w[i] * J[i]; sumK += K[i]; }
  int iA1 = 2 * Nm + 4, iA2 = 2 * Nm + 6, iE = 2 * Nm + 8;
  F(0, 1) = 1;
  F(1, 0) = -(KG + sumK) / JB;
  for (int i = 0; i < Nm; i++) F(1, 2 * i + 4) = K[i] / JB;   // damping zero
  F(1, 2) = KG / JB; F(1, iA1) = KG / JB;
  F(2, 3) = 1; F(2, iE) = -KG / Jm;
  F(3, 2) = -p.wm * p.wm; F(3, 3) = -DC;
  for (int i = 0; i < Nm; i++) {
    F(2 * i + 4, 2 * i + 5) = 1;
    F(2 * i + 5, 0) = p.w[i] * p.w[i];
    F(2 * i + 5, 2 * i + 4) = -p.w[i] * p.w[i];
  }
  F(iA1, iA1 + 1) = 1;
  F(iA1 + 1, 0) = KG / JA1; F(iA1 + 1, 2) = -KG / JA1;
  F(iA1 + 1, iA1) = -(KG + KA1) / JA1; F(iA1 + 1, iA2) = KA1 / JA1;
  F(iA2, iA2 + 1) = 1;
  F(iA2 + 1, iA1) = KA1 / JA2; F(iA2 + 1, iA2) = -(KA1 + KA2) / JA2;
  F(iE, 0) = -1; F(iE, 2) = 1; F(iE, iA1) = 1;
  // rate loop
  F(M, 2) = -p.Kr * (p.Z1 - p.P1); F(M, M) = -p.P1;
  F(M + 1, 2) = -p.Kr * (p.Z2 - p.P2); F(M + 1, M) = (p.Z2 - p.P2); F(M + 1, M + 1) = -p.P2;
  F(3, 2) = -(p.wm * p.wm + p.Kr); F(3, M) = 1; F(3, M + 1) = 1;
  VectorXd G = VectorXd::Zero(n + 2);
  G(3) = p.Kr; G(M + 1) = (p.Z2 - p.P2) * p.Kr;
  return {F, G, n + 2};
}

const double DT = 0.005, TSTEP = 0.5, TEND = 8.0;
const int NS = 1601, KSTEP = 100;

// exact linear tach response to r-step of size rr at t=0.5
vector<double> linear_resp(const Lin& L, double rr) {
  int n = L.n;
  MatrixXd A = MatrixXd::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = L.F * DT; A.block(0, n, n, 1) = L.G * rr * DT;
  MatrixXd E = A.exp();
  VectorXd z = VectorXd::Zero(n + 1); z(n) = 1;
  vector<double> y(NS, 0.0);
  for (int k = KSTEP + 1; k < NS; k++) { z = E * z; y[k] = z(2); }
  return y;
}

inline double ssqrt(double x) { return x >= 0 ? std::sqrt(x) : -std::sqrt(-x); }

struct NLout { vector<double> y; double peakPL; double sat_time; };
// nonlinear: state = 21 linear states (x4 = V P_L / J_m, SI J_m) + dm (mean-pressure deviation, Pa)
NLout nonlinear_resp(const Par& p, const Lin& Lref, double rr, int m, bool limit = true) {
  int n = Lref.n;  // 21
  MatrixXd F = Lref.F; F.row(3).setZero();   // row 3 replaced by hydraulics
  double Jm_si = p.Jm * p.ftlbs2;
  double wm2 = p.wm * p.wm;
  int M = n - 2;
  double peak = 0, sat = 0;
  auto rhs = [&](const VectorXd& s, VectorXd& ds, bool& satflag) {
    VectorXd x = s.head(n);
    ds.head(n) = F * x;
    ds.head(n) += Lref.G * rr;  ds(3) = 0;  // G(3) handled via valve command
    double v = -p.Kr * x(2) + x(M) + x(M + 1) + p.Kr * rr;   // = omega_m^2 u commanded
    double ucmd = v / wm2;                                 // Q/V, motor rad/s
    double i = ucmd / (p.Kq / p.V);                        // valve current, A
    satflag = false;
    if (limit && std::fabs(i) > p.i_limit) { i = std::copysign(p.i_limit, i); satflag = true; }
    double PL = x(3) * Jm_si / p.V, dm = s(n);
    double h = p.dP / 2;
    double QA, QB;
    if (i >= 0) { QA = p.Kv * i * ssqrt(h - dm - PL / 2); QB = p.Kv * i * ssqrt(h + dm - PL / 2); }
    else        { QA = p.Kv * i * ssqrt(h + dm + PL / 2); QB = p.Kv * i * ssqrt(h - dm + PL / 2); }
    double PLd = (QA + QB - 2 * p.V * x(2) - 2 * p.CL * PL) / p.Cl;
    ds(3) = p.V / Jm_si * PLd;
    ds(n) = (QA - QB) / (2 * p.Cl);
  };
  VectorXd s = VectorXd::Zero(n + 1), k1(n + 1), k2(n + 1), k3(n + 1), k4(n + 1);
  double h = DT / m;
  vector<double> y(NS, 0.0);
  bool sf;
  for (int k = KSTEP + 1; k < NS; k++) {
    for (int j = 0; j < m; j++) {
      rhs(s, k1, sf); if (sf) sat += h;
      rhs(s + 0.5 * h * k1, k2, sf);
      rhs(s + 0.5 * h * k2, k3, sf);
      rhs(s + h * k3, k4, sf);
      s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      peak = std::max(peak, std::fabs(s(3) * Jm_si / p.V));
    }
    y[k] = s(2);
  }
  return {y, peak / p.dP, sat};
}

double dev(const vector<double>& a, const vector<double>& b) {
  double num = 0, den = 0;
  for (int k = 0; k < NS; k++) { num = std::max(num, std::fabs((a[k] - a[0]) - (b[k] - b[0]))); den = std::max(den, std::fabs(b[k] - b[0])); }
  return num / den;
}

int main(int argc, char** argv) {
  Par p;
  int m = 40;  // RK4 substeps per 5 ms sample (h = 1.25e-4)
  for (int a = 1; a < argc; a++) {
    std::string s = argv[a];
    auto val = [&](const char* k) { return std::atof(s.substr(std::string(k).size()).c_str()); };
    if (s.rfind("m=", 0) == 0) m = (int)val("m=");
    else if (s.rfind("V=", 0) == 0) p.V = val("V=");
    else if (s.rfind("PS=", 0) == 0) p.PS = val("PS=");
    else if (s.rfind("PR=", 0) == 0) p.PR = val("PR=");
    else if (s.rfind("wcal=", 0) == 0) p.w_cal = val("wcal=");
    else if (s.rfind("ilim=", 0) == 0) p.i_limit = val("ilim=");
    else if (s.rfind("Jconv=", 0) == 0) p.ftlbs2 = val("Jconv=");
    else if (s.rfind("CL=", 0) == 0) p.CL = -1;  // placeholder
  }
  p.derive();
  double DCa = p.CL / p.C;
  printf("# dP=%.6g Pa  C=%.6g m^3/Pa  C_l=%.6g  line volume(beta=1e5 psi)=%.6g m^3\n", p.dP, p.C, p.Cl, p.Cl * 1e5 * p.psi);
  printf("# wmax=%.6g motor rad/s  Kv=%.6g m^3/s/(A sqrt(Pa))  Kq=%.6g m^3/s/A  ke_cal=%.6g  C_L=%.6g m^3/s/Pa\n", p.wmax, p.Kv, p.Kq, p.ke_cal, p.CL);
  printf("# D/C at rest (own lin) = %.6f ; valve share at cal = %.4f ; ke/(2C) = %.6f\n", DCa, p.ke_cal / 2 / (p.DC_report * p.C), p.ke_cal / 2 / p.C);
  Lin La = build(p, DCa), Lb = build(p, p.DC_report);
  // poles check
  {
    VectorXcd ev = Lb.F.eigenvalues();
    printf("# closed-loop poles (report D/C):");
    for (int i = 0; i < ev.size(); i++) printf(" (%.5g,%.5g)", ev(i).real(), ev(i).imag());
    printf("\n");
  }
  double B0 = p.Z1 / p.P1;
  auto rr_of = [&](double a) { return B0 * a * M_PI / 180.0 * p.N; };
  // DC gain check
  {
    VectorXd xs = -Lb.F.fullPivLu().solve(Lb.G * rr_of(1.0));
    printf("# steady tach / commanded motor rate (report) = %.6f\n", xs(2) / (M_PI / 180 * p.N));
  }
  const char* nm[2] = {"(a) own linearization", "(b) report model"};
  auto d_of = [&](double a, int which, int mm, double* peak = nullptr, double* sat = nullptr) {
    const Lin& L = which == 0 ? La : Lb;
    auto yl = linear_resp(L, rr_of(a));
    auto yn = nonlinear_resp(p, La, rr_of(a), mm);
    if (peak) *peak = yn.peakPL;
    if (sat) *sat = yn.sat_time;
    return dev(yn.y, yl);
  };

  if (argc > 1 && std::string(argv[argc-1]) == "extra") {
    // 1) no current limit: where is 5 % for (b) and (a)?
    for (int w = 0; w < 2; w++) {
      const Lin& L = w == 0 ? La : Lb;
      for (double a : {0.1, 0.1225, 0.1245, 0.129}) {
        auto yl = linear_resp(L, rr_of(a));
        auto yn = nonlinear_resp(p, La, rr_of(a), m, false);
        auto yn2 = nonlinear_resp(p, La, rr_of(a), m, true);
        printf("nolimit %s a=%.4f d=%.6f (with limit %.6f, sat %.4f s)\n", nm[w], a, dev(yn.y, yl), dev(yn2.y, yl), yn2.sat_time);
      }
    }
    // 2) second-order perturbation for (a): x = a x1 + a^2 x2, forcing -Kq|i1| P_L1/(2 dP) in Q_L
    {
      int n = La.n; double Jm_si = p.Jm * p.ftlbs2, wm2 = p.wm * p.wm; int M = n - 2;
      double rr = rr_of(1.0);
      VectorXd s = VectorXd::Zero(2 * n);
      auto f = [&](const VectorXd& z) {
        VectorXd d(2 * n);
        VectorXd x1 = z.head(n), x2 = z.tail(n);
        d.head(n) = La.F * x1 + La.G * rr;
        double v = -p.Kr * x1(2) + x1(M) + x1(M + 1) + p.Kr * rr;
        double i1 = v / wm2 / (p.Kq / p.V);
        double PL1 = x1(3) * Jm_si / p.V;
        double dQ = -p.Kq * std::fabs(i1) * PL1 / (2 * p.dP);
        d.tail(n) = La.F * x2; d(n + 3) += p.V / Jm_si * dQ / p.C;
        return d;
      };
      int mm = 40; double h = DT / mm; double m1 = 0, m2 = 0;
      for (int k = KSTEP + 1; k < NS; k++) {
        for (int j = 0; j < mm; j++) {
          VectorXd k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2), k4 = f(s + h * k3);
          s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        m1 = std::max(m1, std::fabs(s(2))); m2 = std::max(m2, std::fabs(s(n + 2)));
      }
      printf("perturbation: max|y1| per (deg/s) = %.6g, max|y2| per (deg/s)^2 = %.6g, d/a -> %.5f per deg/s\n", m1, m2, m2 / m1);
    }
    // 3) 64-m elevation closed-loop poles against Table 6c
    {
      Par q; q.JB = 0.0840; q.r = {0.3782, 0.3936, 0.2729}; q.w = {19.3830, 20.7600, 26.4020}; q.wG = 66.5865;
      q.derive(); Lin L = build(q, 1.2); VectorXcd ev = L.F.eigenvalues();
      printf("64m-EL closed poles:"); for (int i = 0; i < ev.size(); i++) printf(" (%.5g,%.5g)", ev(i).real(), ev(i).imag()); printf("\n");
    }
    return 0;
  }
  // Also: nonlinear vs own-lin for the linear model sanity (tiny amplitude)
  double amps[] = {0.0005, 0.001, 0.002, 0.003, 0.01, 0.03, 0.0365, 0.1, 0.129};
  for (int w = 0; w < 2; w++) {
    printf("\n%s\n   a[deg/s]     d(m=%d)        d(m=%d)     d/a   peak|PL|/dP  sat[s]\n", nm[w], m, 2 * m);
    for (double a : amps) {
      double pk, st;
      double d1 = d_of(a, w, m), d2 = d_of(a, w, 2 * m, &pk, &st);
      printf("  %8.5f  %.8e  %.8e  %.5f  %.5f  %.4f\n", a, d1, d2, d2 / a, pk, st);
    }
    for (double target : {0.01, 0.05}) {
      // bracket on a log scan
      double lo = 0, hi = 0, prev = 1e-4, dprev = d_of(prev, w, m);
      for (double a = 1.25e-4; a < 1.0; a *= 1.25) {
        double d = d_of(a, w, m);
        if ((dprev - target) * (d - target) <= 0) { lo = prev; hi = a; break; }
        prev = a; dprev = d;
      }
      if (hi == 0) { printf("  no crossing of %.2f\n", target); continue; }
      double dlo = d_of(lo, w, m) - target;
      while (hi / lo > 1.0001) {
        double mid = std::sqrt(lo * hi), dm = d_of(mid, w, m) - target;
        if ((dm > 0) == (dlo > 0)) { lo = mid; dlo = dm; } else hi = mid;
      }
      double a = std::sqrt(lo * hi), pk, st;
      double dd = d_of(a, w, 2 * m, &pk, &st);
      printf("  d=%.0f%% at a = %.6f deg/s (first crossing from below-scan); check d(m=2x)=%.6f; peak|PL|/dP=%.4f; sat=%.4f s\n",
             target * 100, a, dd, pk, st);
    }
  }
  return 0;
}
