#pragma once
// The paper's motion model f(x; u, s) = s x + u (section 2.1) on ViSP's template-tracker warp
// interface, so that ViSP's vpTemplateTrackerSSDInverseCompositional can be measured with the
// same 3 degrees of freedom as ActiveSense's tracker. Parameters p = (s - 1, u_x, u_y), points
// X = (column, row) in the reference image, as in ViSP's own warps. bench/ only: ViSP is GPL-2
// and nothing of it enters the library.

#include <visp3/tt/vpTemplateTrackerWarp.h>

namespace activesense::bench {

class VispTranslationScaleWarp final : public vpTemplateTrackerWarp {
 public:
  VispTranslationScaleWarp() { nbParam = 3; }

  void computeCoeff(const vpColVector&) override {}
  void computeDenom(vpColVector&, const vpColVector&) override {}

  // d(s X + u)/dp at X.
  void dWarp(const vpColVector& X, const vpColVector&, const vpColVector&, vpMatrix& dM) override {
    dM[0][0] = X[0];
    dM[0][1] = 1.0;
    dM[0][2] = 0.0;
    dM[1][0] = X[1];
    dM[1][1] = 0.0;
    dM[1][2] = 1.0;
  }
  // The derivative of W(p) o W(dp) at dp = 0: the linear part s times dW/dp at p = 0.
  void dWarpCompo(const vpColVector&, const vpColVector&, const vpColVector& p, const double* dwdp0,
                  vpMatrix& dM) override {
    const double scale = 1.0 + p[0];
    for (unsigned int i = 0; i < nbParam; ++i) {
      dM[0][i] = scale * dwdp0[i];
      dM[1][i] = scale * dwdp0[i + nbParam];
    }
  }
  void getdW0(const int& v, const int& u, const double& dv, const double& du, double* dIdW) override {
    dIdW[0] = u * du + v * dv;
    dIdW[1] = du;
    dIdW[2] = dv;
  }
  void getdWdp0(const int& v, const int& u, double* dIdW) override {
    dIdW[0] = u;
    dIdW[1] = 1.0;
    dIdW[2] = 0.0;
    dIdW[3] = v;
    dIdW[4] = 0.0;
    dIdW[5] = 1.0;
  }
  void getParamInverse(const vpColVector& p, vpColVector& p_inv) const override {
    const double scale = 1.0 + p[0];
    p_inv[0] = 1.0 / scale - 1.0;
    p_inv[1] = -p[1] / scale;
    p_inv[2] = -p[2] / scale;
  }
  void getParamPyramidDown(const vpColVector& p, vpColVector& p_down) override {
    p_down[0] = p[0];
    p_down[1] = p[1] / 2.0;
    p_down[2] = p[2] / 2.0;
  }
  void getParamPyramidUp(const vpColVector& p, vpColVector& p_up) override {
    p_up[0] = p[0];
    p_up[1] = p[1] * 2.0;
    p_up[2] = p[2] * 2.0;
  }
  bool isESMcompatible() const override { return false; }
  // W(p1) o W(p2): s1 (s2 X + u2) + u1.
  void pRondp(const vpColVector& p1, const vpColVector& p2, vpColVector& p12) const override {
    const double s1 = 1.0 + p1[0], s2 = 1.0 + p2[0];
    p12[0] = s1 * s2 - 1.0;
    p12[1] = s1 * p2[1] + p1[1];
    p12[2] = s1 * p2[2] + p1[2];
  }
  void warpX(const int& v1, const int& u1, double& v2, double& u2, const vpColVector& p) override {
    const double scale = 1.0 + p[0];
    u2 = scale * u1 + p[1];
    v2 = scale * v1 + p[2];
  }
  void warpX(const vpColVector& X1, vpColVector& X2, const vpColVector& p) override {
    const double scale = 1.0 + p[0];
    X2[0] = scale * X1[0] + p[1];
    X2[1] = scale * X1[1] + p[2];
  }
  // As ViSP's own warps: applied with the parameters of the inverse.
  void warpXInv(const vpColVector& X1, vpColVector& X2, const vpColVector& p) override { warpX(X1, X2, p); }
};

}  // namespace activesense::bench
