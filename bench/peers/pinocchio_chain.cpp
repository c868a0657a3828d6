// Pinocchio peer for `pendulum_cart_<n>`: ABA (the articulated-body algorithm) on the same
// planar chain (prismatic cart along x, n revolute joints about z, point masses at the link
// ends, gravity -y), at the same state as kane's u_dot bench. Pinocchio's joint angles are
// relative; kane's are absolute (theta_i = q_i - q_{i-1}), so the state is mapped and the
// accelerations are mapped back (absolute = running sums) before printing.
// usage: pinocchio_chain <n>  -> "<ns per call> <u'_0> ... <u'_n>"
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv) {
  using namespace pinocchio;
  const int n = argc > 1 ? std::atoi(argv[1]) : 1;
  const int nn = n + 1;
  // kane's bench parameters p_k = 1 + 0.1 k in the order m0..mn, l1..ln, g.
  auto par = [](int k) { return 1.0 + 0.1 * k; };
  const double g = par(2 * n + 1);
  Model model;
  model.gravity.linear(Eigen::Vector3d(0, -g, 0));
  JointIndex parent = model.addJoint(0, JointModelPX(), SE3::Identity(), "cart");
  model.appendBodyToJoint(parent, Inertia(par(0), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()), SE3::Identity());
  double prev_len = 0.0;
  for (int i = 1; i <= n; i++) {
    SE3 place(Eigen::Matrix3d::Identity(), Eigen::Vector3d(prev_len, 0, 0));
    parent = model.addJoint(parent, JointModelRZ(), place, "link" + std::to_string(i));
    const double len = par(nn + i - 1);
    model.appendBodyToJoint(parent, Inertia(par(i), Eigen::Vector3d(len, 0, 0), Eigen::Matrix3d::Zero()), SE3::Identity());
    prev_len = len;
  }
  Data data(model);
  Eigen::VectorXd q(nn), v(nn), tau = Eigen::VectorXd::Zero(nn);
  double qa_prev = 0.0, ua_prev = 0.0;
  for (int i = 0; i < nn; i++) {
    const double qa = 0.3 + 0.17 * i, ua = 0.5 - 0.11 * i;
    q[i] = i == 0 ? qa : qa - (i == 1 ? 0.0 : qa_prev);
    v[i] = i == 0 ? ua : ua - (i == 1 ? 0.0 : ua_prev);
    qa_prev = qa;
    ua_prev = ua;
  }
  using clk = std::chrono::steady_clock;
  long iters = 1;
  for (;;) {
    auto t = clk::now();
    for (long k = 0; k < iters; k++) aba(model, data, q, v, tau);
    if (std::chrono::duration<double>(clk::now() - t).count() > 0.05) break;
    iters *= 2;
  }
  double best = 1e30;
  for (int r = 0; r < 5; r++) {
    auto t = clk::now();
    for (long k = 0; k < iters; k++) aba(model, data, q, v, tau);
    best = std::min(best, std::chrono::duration<double>(clk::now() - t).count() * 1e9 / iters);
  }
  std::printf("%.3f", best);
  double acc = 0.0;
  for (int i = 0; i < nn; i++) {
    const double a = data.ddq[i];
    if (i == 0) std::printf(" %.17g", a);
    else { acc = (i == 1 ? 0.0 : acc) + a; std::printf(" %.17g", acc); }
  }
  std::printf("\n");
  return 0;
}
