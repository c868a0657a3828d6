// Pinocchio peer for kane's derivative functions (bench/peers/derivatives.sh): the analytic
// derivatives computeABADerivatives (ddq_dq, ddq_dv, Minv into Data) and
// computeRNEADerivatives (dtau_dq, dtau_dv, M into Data), computeMinverse (its upper triangle),
// and aba for scale, each timed over every state of the fixture in turn. The model is rebuilt
// from derivatives/export.py's numbers with the header-only API (common.hpp), so the whole
// harness is compiled alike.
// usage: pinocchio_derivatives <model> <states>
//   -> "aba <ns> aba_derivatives <ns> rnea_derivatives <ns> minverse <ns>" (ns per call, the
//      mean over the states, best of 5), then "ddq_dq_error <e> dtau_dq_error <e>": the worst
//      over the states of |x - x_ref| / |x_ref| against the fixture's (Pinocchio's Python
//      bindings on the same states: that the model rebuilt here is the fixture's)
#include "common.hpp"
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>

using namespace pinocchio;

int main(int argc, char **argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pinocchio_derivatives <model> <states>\n");
    return 2;
  }
  const Model model = bench::read_model(argv[1]);
  const std::vector<bench::State> states = bench::read_states(argv[2], model);
  const int n = static_cast<int>(states.size()), nv = model.nv;
  Data data(model);
  const double t_aba = bench::best_ns(n, [&](int k) {
    const auto &s = states[k];
    aba(model, data, s.q, s.v, s.tau);
  });
  const double t_fd = bench::best_ns(n, [&](int k) {
    const auto &s = states[k];
    computeABADerivatives(model, data, s.q, s.v, s.tau);
  });
  const double t_id = bench::best_ns(n, [&](int k) {
    const auto &s = states[k];
    computeRNEADerivatives(model, data, s.q, s.v, s.a);
  });
  const double t_minv = bench::best_ns(n, [&](int k) { computeMinverse(model, data, states[k].q); });
  double e_fd = 0, e_id = 0;
  for (const auto &s : states) {
    computeABADerivatives(model, data, s.q, s.v, s.tau);
    e_fd = std::max(e_fd, bench::relative(nv, [&](int i, int j) { return data.ddq_dq(i, j); }, s.ddq_dq));
    computeRNEADerivatives(model, data, s.q, s.v, s.a);
    e_id = std::max(e_id, bench::relative(nv, [&](int i, int j) { return data.dtau_dq(i, j); }, s.dtau_dq));
  }
  std::printf("aba %.1f aba_derivatives %.1f rnea_derivatives %.1f minverse %.1f\n", t_aba, t_fd, t_id, t_minv);
  std::printf("ddq_dq_error %.3e dtau_dq_error %.3e\n", e_fd, e_id);
  return 0;
}
