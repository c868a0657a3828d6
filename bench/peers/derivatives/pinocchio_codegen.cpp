// Pinocchio's generated code as a peer for kane's derivative functions
// (bench/peers/derivatives.sh, CODEGEN=1): pinocchio/codegen/cppadcg-algo.hpp traces an
// algorithm with CppAD::AD<CppAD::cg::CG<double>> and CppADCodeGen writes it as C, which gcc
// compiles to a shared library: CodeGenABADerivatives (ddq_dq, ddq_dv, ddq_dtau),
// CodeGenRNEADerivatives (dtau_dq, dtau_dv, dtau_da), CodeGenMinv (the upper triangle of
// M^{-1}) and CodeGenABA (u' only: no Jacobian) for scale. The model is rebuilt from
// derivatives/export.py's numbers with the header-only API (common.hpp).
//
// Each library is generated once into <cache dir> (cg_<function>_model.so, with the C sources
// in cg_<function>_model.src/ and the times it took in cg_<function>_model.times) and loaded
// from there on later runs. The generated C is compiled with gcc -O3 -march=native (Pinocchio's
// compileLib would pass its options as one argument; a GccCompiler is set up here instead).
// Timed: the raw call of the generated function (GenericModel::ForwardZero on inputs packed
// beforehand, [q, v, tau] or [q, v, a] or [q]), as pinocchio_derivatives.cpp times the
// analytic functions: every state of the fixture in turn, best of 5, ns per call.
//
// usage: pinocchio_codegen <model> <states> <cache dir>
//   -> "aba <ns> aba_derivatives <ns> rnea_derivatives <ns> minverse <ns>",
//      "ddq_dq_error <e> dtau_dq_error <e>" (against the fixture, as pinocchio_derivatives),
//      then per function "build <function> trace_s <s> source_s <s> gcc_s <s> source_mb <MB>
//      <fresh|cached>": CppAD's tape and its optimisation, CppADCodeGen's C, gcc (compile and
//      link), the C's size; "cached" when the library was already there (the times are then
//      those of the run that made it).
#include <cppad/cg/configure.hpp>  // CPPAD_CG_VERSION, which cppadcg-algo.hpp reads
#include <pinocchio/codegen/cppadcg-algo.hpp>
#include "common.hpp"
#include <filesystem>

using namespace pinocchio;
using clk = std::chrono::steady_clock;

static double since(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }

// gcc, with the time it spends compiling and linking.
struct TimedGcc : CppAD::cg::GccCompiler<double> {
  double seconds = 0;
  void compileSources(const std::map<std::string, std::string> &sources, bool pic,
                      CppAD::cg::JobTimer *timer) override {
    const auto t = clk::now();
    CppAD::cg::GccCompiler<double>::compileSources(sources, pic, timer);
    seconds += since(t);
  }
  void buildDynamic(const std::string &library, CppAD::cg::JobTimer *timer) override {
    const auto t = clk::now();
    CppAD::cg::GccCompiler<double>::buildDynamic(library, timer);
    seconds += since(t);
  }
};

// A CodeGen* of Pinocchio, its library made (or found) in `dir`, and its raw call.
template <class G> struct Generated : G {
  std::string name;
  double trace_s = 0, source_s = 0, gcc_s = 0, source_mb = 0;
  bool cached = true;
  std::vector<double> y;

  Generated(const Model &model, const std::string &function, const std::string &dir, bool jacobian)
      : G(model, function, dir + "/cg_" + function), name(function) {
    this->build_jacobian = jacobian;
    const std::string lib = this->library_name;  // dir/cg_<function>_<model.name>
    const std::string so = lib + CppAD::cg::system::SystemInfo<>::DYNAMIC_LIB_EXTENSION, times = lib + ".times";
    std::ifstream recorded(times);
    if (!(std::filesystem::exists(so) && recorded >> trace_s >> source_s >> gcc_s >> source_mb)) {
      cached = false;
      std::filesystem::remove_all(lib + ".src");
      auto t = clk::now();
      this->initLib();  // buildMap: CppAD's tape of the algorithm, optimised
      trace_s = since(t);
      TimedGcc gcc;
      gcc.setCompileFlags({"-O3", "-march=native"});
      gcc.setCompileLibFlags({"-O3", "-march=native", "-shared", "-rdynamic"});
      gcc.setTemporaryFolder(lib + ".tmp");
      gcc.setSourcesFolder(lib + ".src");
      gcc.setSaveToDiskFirst(true);
      t = clk::now();
      this->dynamicLibManager_ptr->createDynamicLibrary(gcc, false);
      gcc_s = gcc.seconds;
      source_s = since(t) - gcc_s;
      for (const auto &f : std::filesystem::recursive_directory_iterator(lib + ".src"))
        if (f.is_regular_file()) source_mb += f.file_size() / 1e6;
      std::ofstream(times) << trace_s << " " << source_s << " " << gcc_s << " " << source_mb << "\n";
    }
    this->dynamicLib_ptr.reset(new CppAD::cg::LinuxDynamicLib<double>(so));
    this->generatedFun_ptr = this->dynamicLib_ptr->model(this->function_name.c_str());
    y.resize(this->getOutputDimension());
  }

  void call(const Eigen::VectorXd &x) {
    this->generatedFun_ptr->ForwardZero(CppAD::cg::ArrayView<const double>(x.data(), x.size()),
                                        CppAD::cg::ArrayView<double>(y.data(), y.size()));
  }

  void report() const {
    std::printf("build %s trace_s %.2f source_s %.2f gcc_s %.2f source_mb %.1f %s\n", name.c_str(), trace_s,
                source_s, gcc_s, source_mb, cached ? "cached" : "fresh");
  }
};

static Eigen::VectorXd pack(std::initializer_list<const Eigen::VectorXd *> parts) {
  Eigen::Index n = 0;
  for (auto p : parts) n += p->size();
  Eigen::VectorXd x(n);
  n = 0;
  for (auto p : parts) {
    x.segment(n, p->size()) = *p;
    n += p->size();
  }
  return x;
}

int main(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: pinocchio_codegen <model> <states> <cache dir>\n");
    return 2;
  }
  Model model = bench::read_model(argv[1]);
  model.name = "model";
  const std::vector<bench::State> states = bench::read_states(argv[2], model);
  const std::string dir = argv[3];
  std::filesystem::create_directories(dir);
  const int n = static_cast<int>(states.size()), nv = model.nv;
  Generated<CodeGenABA<double>> fd(model, "aba", dir, false);
  Generated<CodeGenABADerivatives<double>> dfd(model, "partial_aba", dir, false);
  Generated<CodeGenRNEADerivatives<double>> did(model, "partial_rnea", dir, false);
  Generated<CodeGenMinv<double>> minv(model, "minv", dir, false);
  std::vector<Eigen::VectorXd> x_tau, x_a, x_q;
  for (const auto &s : states) {
    x_tau.push_back(pack({&s.q, &s.v, &s.tau}));
    x_a.push_back(pack({&s.q, &s.v, &s.a}));
    x_q.push_back(s.q);
  }
  const double t_aba = bench::best_ns(n, [&](int k) { fd.call(x_tau[k]); });
  const double t_fd = bench::best_ns(n, [&](int k) { dfd.call(x_tau[k]); });
  const double t_id = bench::best_ns(n, [&](int k) { did.call(x_a[k]); });
  const double t_minv = bench::best_ns(n, [&](int k) { minv.call(x_q[k]); });
  double e_fd = 0, e_id = 0;
  for (int k = 0; k < n; k++) {
    dfd.call(x_tau[k]);  // ddq_dq first, row-major
    e_fd = std::max(e_fd, bench::relative(nv, [&](int i, int j) { return dfd.y[i * nv + j]; }, states[k].ddq_dq));
    did.call(x_a[k]);
    e_id = std::max(e_id, bench::relative(nv, [&](int i, int j) { return did.y[i * nv + j]; }, states[k].dtau_dq));
  }
  std::printf("aba %.1f aba_derivatives %.1f rnea_derivatives %.1f minverse %.1f\n", t_aba, t_fd, t_id, t_minv);
  std::printf("ddq_dq_error %.3e dtau_dq_error %.3e\n", e_fd, e_id);
  fd.report();
  dfd.report();
  did.report();
  minv.report();
  return 0;
}
