// What pinocchio_derivatives.cpp and pinocchio_codegen.cpp share (bench/peers/derivatives.sh):
// the model rebuilt from export.py's numbers with the header-only API (as pinocchio_robot.cpp),
// the states, the timing loop and the error measure.
#pragma once
#include <pinocchio/multibody.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace bench {
using namespace pinocchio;

inline JointIndex add_joint(Model &model, JointIndex parent, const std::string &kind, const Eigen::Vector3d &axis,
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

inline std::ifstream open(const char *path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path);
    std::exit(2);
  }
  return in;
}

// export.py's model file: nq nv joints, then one line per joint.
inline Model read_model(const char *path) {
  std::ifstream in = open(path);
  int nq, nv, njoints;
  in >> nq >> nv >> njoints;
  Model model;
  for (int i = 0; i < njoints; i++) {
    int parent;
    std::string kind;
    Eigen::Vector3d axis, p, lever;
    Eigen::Matrix3d r;
    double mass, xx, xy, yy, xz, yz, zz;
    in >> parent >> kind >> axis[0] >> axis[1] >> axis[2];
    for (int k = 0; k < 9; k++) in >> r(k / 3, k % 3);
    in >> p[0] >> p[1] >> p[2] >> mass >> lever[0] >> lever[1] >> lever[2] >> xx >> xy >> yy >> xz >> yz >> zz;
    JointIndex j = add_joint(model, parent, kind, axis, SE3(r, p), "j" + std::to_string(i + 1));
    Eigen::Matrix3d inertia;
    inertia << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    model.appendBodyToJoint(j, Inertia(mass, lever, inertia), SE3::Identity());
  }
  if (!in || model.nq != nq || model.nv != nv) {
    std::fprintf(stderr, "%s: not a model export.py wrote\n", path);
    std::exit(2);
  }
  return model;
}

// One state of export.py's states file; the matrices row-major, as the fixture has them.
struct State {
  Eigen::VectorXd q, v, a, tau;
  std::vector<double> ddq_dq, dtau_dq;
};

inline std::vector<State> read_states(const char *path, const Model &model) {
  std::ifstream in = open(path);
  int count;
  in >> count;
  const int nv = model.nv;
  auto vector = [&](int n) {
    Eigen::VectorXd x(n);
    for (int k = 0; k < n; k++) in >> x[k];
    return x;
  };
  auto matrix = [&] {
    std::vector<double> x(nv * nv);
    for (double &e : x) in >> e;
    return x;
  };
  std::vector<State> states;
  for (int s = 0; s < count; s++) {
    State st;
    st.q = vector(model.nq);
    st.v = vector(nv);
    st.a = vector(nv);
    st.tau = vector(nv);
    st.ddq_dq = matrix();
    st.dtau_dq = matrix();
    states.push_back(st);
  }
  if (!in || states.empty()) {
    std::fprintf(stderr, "%s: the states file ends early\n", path);
    std::exit(2);
  }
  return states;
}

// f(k) for k = 0 .. states-1 is one batch; iterations doubled past 50 ms, then the best of 5
// rounds, as ns per call.
template <class F> double best_ns(int states, F f) {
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

// |x - ref| / |ref| (Frobenius norms): x row-major through `at(i, j)`, ref row-major.
template <class At> double relative(int n, At at, const std::vector<double> &ref) {
  double d = 0, r = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      const double e = at(i, j) - ref[i * n + j];
      d += e * e;
      r += ref[i * n + j] * ref[i * n + j];
    }
  return r > 0 ? std::sqrt(d / r) : std::sqrt(d);
}
}  // namespace bench
