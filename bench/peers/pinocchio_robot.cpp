// Pinocchio peer for the URDF robots: ABA, RNEA and CRBA on the model export_robot.py writes
// (rebuilt here with the header-only API, so the whole harness is compiled alike), at the
// state it writes, the one kane's robots/examples/timing.rs times.
// usage: pinocchio_robot < model.txt  -> "aba <ns> rnea <ns> crba <ns>" then ABA's u'
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

using namespace pinocchio;

static JointIndex add_joint(Model &model, JointIndex parent, const std::string &kind, const Eigen::Vector3d &axis,
                            const SE3 &place, const std::string &name) {
  if (kind == "RX") return model.addJoint(parent, JointModelRX(), place, name);
  if (kind == "RY") return model.addJoint(parent, JointModelRY(), place, name);
  if (kind == "RZ") return model.addJoint(parent, JointModelRZ(), place, name);
  if (kind == "PX") return model.addJoint(parent, JointModelPX(), place, name);
  if (kind == "PY") return model.addJoint(parent, JointModelPY(), place, name);
  if (kind == "PZ") return model.addJoint(parent, JointModelPZ(), place, name);
  if (kind == "FreeFlyer") return model.addJoint(parent, JointModelFreeFlyer(), place, name);
  if (kind == "RevoluteUnaligned") return model.addJoint(parent, JointModelRevoluteUnaligned(axis), place, name);
  if (kind == "PrismaticUnaligned") return model.addJoint(parent, JointModelPrismaticUnaligned(axis), place, name);
  std::fprintf(stderr, "unknown joint type %s\n", kind.c_str());
  std::exit(2);
}

template <class F> static double best_ns(F f) {
  using clk = std::chrono::steady_clock;
  long iters = 1;
  for (;;) {
    auto t = clk::now();
    for (long k = 0; k < iters; k++) f();
    if (std::chrono::duration<double>(clk::now() - t).count() > 0.05) break;
    iters *= 2;
  }
  double best = 1e30;
  for (int r = 0; r < 5; r++) {
    auto t = clk::now();
    for (long k = 0; k < iters; k++) f();
    best = std::min(best, std::chrono::duration<double>(clk::now() - t).count() * 1e9 / iters);
  }
  return best;
}

int main() {
  int nq, nv, njoints;
  std::cin >> nq >> nv >> njoints;
  Model model;
  for (int i = 0; i < njoints; i++) {
    int parent;
    std::string kind;
    Eigen::Vector3d axis, p, lever;
    Eigen::Matrix3d r;
    double mass, xx, xy, yy, xz, yz, zz;
    std::cin >> parent >> kind >> axis[0] >> axis[1] >> axis[2];
    for (int k = 0; k < 9; k++) std::cin >> r(k / 3, k % 3);
    std::cin >> p[0] >> p[1] >> p[2] >> mass >> lever[0] >> lever[1] >> lever[2] >> xx >> xy >> yy >> xz >> yz >> zz;
    JointIndex j = add_joint(model, parent, kind, axis, SE3(r, p), "j" + std::to_string(i + 1));
    Eigen::Matrix3d inertia;
    inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    model.appendBodyToJoint(j, Inertia(mass, lever, inertia), SE3::Identity());
  }
  Data data(model);
  Eigen::VectorXd q(nq), v(nv), a(nv), tau(nv);
  for (int k = 0; k < nq; k++) std::cin >> q[k];
  for (auto *x : {&v, &a, &tau})
    for (int k = 0; k < nv; k++) std::cin >> (*x)[k];
  const double t_aba = best_ns([&] { aba(model, data, q, v, tau); });
  const double t_rnea = best_ns([&] { rnea(model, data, q, v, a); });
  const double t_crba = best_ns([&] { crba(model, data, q); });
  std::printf("aba %.1f rnea %.1f crba %.1f\n", t_aba, t_rnea, t_crba);
  aba(model, data, q, v, tau);
  for (int k = 0; k < nv; k++) std::printf("%s%.17g", k ? " " : "", data.ddq[k]);
  std::printf("\n");
  return 0;
}
