// Pinocchio peer for kane's contact sets (bench/peers/contacts.sh): constraintDynamics with one
// RigidConstraintModel per contact (CONTACT_3D or CONTACT_6D at the frame, LOCAL_WORLD_ALIGNED,
// ProximalSettings(1e-12, 0, 1): one exact solve, no proximal term), and ABA on the same model
// for scale, each timed over every state of the fixture in turn. The model is rebuilt from
// contacts/export.py's numbers with the header-only API (as pinocchio_robot.cpp), so the whole
// harness is compiled alike.
// usage: pinocchio_contacts < contacts.model
//   -> "aba <ns> constraint_dynamics <ns> derivatives <ns>" (ns per call, the mean over the states,
//      best of 5; "derivatives": constraintDynamics then computeConstraintDynamicsDerivatives)
//      then "ddq_error <e> lambda_error <e>": the worst over the states of |x - x_ref| / |x_ref|
//      against the fixture's dense KKT solve
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/constrained-dynamics-derivatives.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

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

// f(k) for k = 0 .. states-1 is one batch; iterations doubled past 50 ms, then the best of 5
// rounds, as ns per call.
template <class F> static double best_ns(int states, F f) {
  using clk = std::chrono::steady_clock;
  long iters = 1;
  for (;;) {
    auto t = clk::now();
    for (long i = 0; i < iters; i++)
      for (int k = 0; k < states; k++) f(k);
    if (std::chrono::duration<double>(clk::now() - t).count() > 0.05) break;
    iters *= 2;
  }
  double best = 1e30;
  for (int r = 0; r < 5; r++) {
    auto t = clk::now();
    for (long i = 0; i < iters; i++)
      for (int k = 0; k < states; k++) f(k);
    best = std::min(best, std::chrono::duration<double>(clk::now() - t).count() * 1e9 / (iters * states));
  }
  return best;
}

static Eigen::VectorXd read(int n) {
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; k++) std::cin >> x[k];
  return x;
}

static double relative(const Eigen::VectorXd &x, const Eigen::VectorXd &ref) {
  const double n = ref.norm();
  return n > 0 ? (x - ref).norm() / n : (x - ref).norm();
}

int main() {
  int nq, nv, njoints, ncontacts, nstates;
  std::cin >> nq >> nv >> njoints >> ncontacts >> nstates;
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
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(RigidConstraintModel) cmodels;
  int rows = 0;
  for (int c = 0; c < ncontacts; c++) {
    int joint, dim;
    Eigen::Matrix3d r;
    Eigen::Vector3d p;
    std::cin >> joint >> dim;
    for (int k = 0; k < 9; k++) std::cin >> r(k / 3, k % 3);
    std::cin >> p[0] >> p[1] >> p[2];
    cmodels.push_back(RigidConstraintModel(dim == 6 ? CONTACT_6D : CONTACT_3D, model, JointIndex(joint), SE3(r, p),
                                           LOCAL_WORLD_ALIGNED));
    rows += dim;
  }
  PINOCCHIO_STD_VECTOR_WITH_EIGEN_ALLOCATOR(RigidConstraintData) cdatas;
  for (const auto &cm : cmodels) cdatas.push_back(RigidConstraintData(cm));
  std::vector<Eigen::VectorXd> q, v, tau, ddq_ref, lambda_ref;
  for (int s = 0; s < nstates; s++) {
    q.push_back(read(nq));
    v.push_back(read(nv));
    tau.push_back(read(nv));
    ddq_ref.push_back(read(nv));
    lambda_ref.push_back(read(rows));
  }
  if (!std::cin) {
    std::fprintf(stderr, "pinocchio_contacts: the model file ends early\n");
    return 2;
  }
  Data data(model);
  initConstraintDynamics(model, data, cmodels, cdatas);
  ProximalSettings settings(1e-12, 0, 1);
  const double t_aba = best_ns(nstates, [&](int k) { aba(model, data, q[k], v[k], tau[k]); });
  const double t_cd = best_ns(nstates, [&](int k) {
    constraintDynamics(model, data, q[k], v[k], tau[k], cmodels, cdatas, settings);
  });
  // The derivatives need constraintDynamics on the same data first: timed together.
  const double t_derivatives = best_ns(nstates, [&](int k) {
    constraintDynamics(model, data, q[k], v[k], tau[k], cmodels, cdatas, settings);
    computeConstraintDynamicsDerivatives(model, data, cmodels, cdatas, settings);
  });
  double e_ddq = 0, e_lambda = 0;
  for (int k = 0; k < nstates; k++) {
    constraintDynamics(model, data, q[k], v[k], tau[k], cmodels, cdatas, settings);
    e_ddq = std::max(e_ddq, relative(data.ddq, ddq_ref[k]));
    e_lambda = std::max(e_lambda, relative(data.lambda_c, lambda_ref[k]));
  }
  std::printf("aba %.1f constraint_dynamics %.1f derivatives %.1f\n", t_aba, t_cd, t_derivatives);
  std::printf("ddq_error %.3e lambda_error %.3e\n", e_ddq, e_lambda);
  return 0;
}
