// bench_descriptors [MESH] [--reps R] [--subdivisions S] [--accuracy]: every
// shape descriptor of MESH after S Loop subdivisions (default 2: a ~750-vertex
// human_seg mesh becomes ~12k vertices), timed part by part (Laplacian
// assembly, eigenpairs, WKS, SI-HKS, curvatures, AGD, normalized WCA and SWCA
// matrices). The eigen solver is timed beside its peer, Spectra's own
// SymShiftInvert (a SparseLU of L - sigma M, no deflation), on the same
// operator; AGD beside one exact ICH run per source. With --accuracy, the AGD
// quadrature is also compared with the exact all-sources value on the
// unsubdivided mesh for several source counts. One JSON line per measurement,
// times are medians over R repetitions (after one warm-up) in seconds.
//
// MESH defaults to the first .obj (in name order) of the shared human_seg
// training set.

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include <omp.h>

#include "benchmarks/bench_median.hpp"
#include "host/core/error.hpp"
#include "host/descriptors/shape_descriptors.hpp"
#include "host/geodesic/ich_geodesic.hpp"
#include "host/mesh/loop_subdivision.hpp"
#include "host/mesh/mesh_validation.hpp"

using namespace patchseg;

namespace {

using Clock = std::chrono::steady_clock;

using patchseg::bench::median;

// Median seconds of `reps` runs of `f` after one warm-up run.
double time_median(int reps, const std::function<void()>& f) {
  f();
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto start = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  return median(t);
}

std::string default_mesh() {
  const std::filesystem::path dir = std::filesystem::path(PATCHSEG_SHARED_DATA) / "human_seg" / "train";
  std::vector<std::string> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".obj") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error("no mesh given and none found under " + dir.string());
  return files.front();
}

// The peer: Spectra's stock generalized shift-invert (SparseLU), k pairs.
Eigen::VectorXd spectra_stock_eigenvalues(const LaplaceBeltrami& lb, int k, double sigma) {
  const int n = static_cast<int>(lb.stiffness.rows());
  Eigen::SparseMatrix<double> mass(n, n);
  std::vector<Eigen::Triplet<double>> t;
  for (int v = 0; v < n; ++v) t.emplace_back(v, v, lb.mass[v]);
  mass.setFromTriplets(t.begin(), t.end());
  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOp = Spectra::SparseSymMatProd<double>;
  Op op(lb.stiffness, mass);
  BOp bop(mass);
  Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> solver(op, bop, k, std::max(2 * k + 1, k + 20),
                                                                                sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful) throw Error("stock Spectra did not converge");
  return solver.eigenvalues();
}

}  // namespace

int main(int argc, char** argv) try {
  std::string path;
  int reps = 3, subdivisions = 2;
  bool accuracy = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc)
      reps = std::stoi(argv[++i]);
    else if (a == "--subdivisions" && i + 1 < argc)
      subdivisions = std::stoi(argv[++i]);
    else if (a == "--accuracy")
      accuracy = true;
    else
      path = a;
  }
  if (path.empty()) path = default_mesh();
  const TriangleMesh base = load_mesh(path).working;
  TriangleMesh mesh = base;
  for (int s = 0; s < subdivisions; ++s) mesh = loop_subdivide(mesh).mesh;
  const ShapeDescriptorOptions defaults;
  const int threads = omp_get_max_threads();
  const auto line = [&](nlohmann::json j) {
    j["mesh"] = std::filesystem::path(path).filename().string();
    j["vertices"] = mesh.num_vertices();
    j["threads"] = threads;
    std::cout << j.dump() << std::endl;
  };

  LaplaceBeltrami lb;
  const double t_laplacian = time_median(reps, [&] { lb = laplace_beltrami(mesh); });
  line({{"part", "laplacian"}, {"median_s", t_laplacian}});

  LaplacianSpectrum spectrum;
  const double t_eigen = time_median(reps, [&] { spectrum = laplacian_spectrum(lb, defaults.spectrum); });
  double area = 0.0;
  for (double m : lb.mass) area += m;
  const double sigma = defaults.spectrum.shift_area_ratio / area;
  Eigen::VectorXd stock;
  const double t_stock = time_median(
      std::max(1, reps / 2), [&] { stock = spectra_stock_eigenvalues(lb, defaults.spectrum.num_eigenpairs, sigma); });
  std::sort(stock.data(), stock.data() + stock.size());
  const double max_difference = (stock - spectrum.eigenvalues).cwiseAbs().maxCoeff() / spectrum.eigenvalues.maxCoeff();
  line({{"part", "eigen"},
        {"k", defaults.spectrum.num_eigenpairs},
        {"median_s", t_eigen},
        {"lanczos_restarts", spectrum.iterations},
        {"peer", "spectra SymShiftInvert (SparseLU)"},
        {"peer_median_s", t_stock},
        {"speedup", t_stock / t_eigen},
        {"max_relative_eigenvalue_difference", max_difference}});

  DescriptorBlock block;
  line({{"part", "wks"}, {"median_s", time_median(reps, [&] { block = wave_kernel_signature(spectrum); })}});
  line({{"part", "sihks"}, {"median_s", time_median(reps, [&] { block = scale_invariant_hks(spectrum); })}});
  VertexCurvatures curvatures;
  line({{"part", "curvature"}, {"median_s", time_median(reps, [&] { curvatures = vertex_curvatures(mesh); })}});

  AverageGeodesicDistance agd;
  const double t_agd = time_median(reps, [&] { agd = average_geodesic_distance(mesh, defaults.agd); });
  IchGeodesicSolver solver(mesh);
  GeodesicResult result;
  const double t_ich = time_median(reps, [&] { solver.compute(agd.sources.front(), {}, result); });
  line({{"part", "agd"},
        {"sources", static_cast<int>(agd.sources.size())},
        {"median_s", t_agd},
        {"peer", "one full ICH run (serial)"},
        {"peer_median_s", t_ich},
        {"agd_over_sources_times_ich", t_agd / (t_ich * static_cast<double>(agd.sources.size()))}});

  for (const char* set : {"WCA", "SWCA"}) {
    ShapeDescriptorOptions options;
    options.feature_set = set;
    ShapeDescriptors d;
    const double t = time_median(reps, [&] { d = compute_shape_descriptors(mesh, options); });
    line({{"part", std::string("all_") + set}, {"channels", d.num_channels()}, {"median_s", t}});
  }

  if (accuracy) {
    AgdOptions exact_options;
    exact_options.num_sources = 0;
    const auto start = Clock::now();
    const AverageGeodesicDistance exact = average_geodesic_distance(base, exact_options);
    const double t_exact = std::chrono::duration<double>(Clock::now() - start).count();
    for (int k : {16, 32, 64, 128}) {
      AgdOptions options;
      options.num_sources = k;
      const AverageGeodesicDistance approx = average_geodesic_distance(base, options);
      double sum = 0.0, worst = 0.0;
      for (int v = 0; v < base.num_vertices(); ++v) {
        if (!(exact.distance[v] > 0.0)) continue;
        const double e = std::abs(approx.distance[v] - exact.distance[v]) / exact.distance[v];
        sum += e;
        worst = std::max(worst, e);
      }
      std::cout << nlohmann::json{{"part", "agd_accuracy"},
                                  {"mesh", std::filesystem::path(path).filename().string()},
                                  {"vertices", base.num_vertices()},
                                  {"sources", k},
                                  {"mean_relative_error", sum / base.num_vertices()},
                                  {"max_relative_error", worst},
                                  {"exact_s", t_exact}}
                       .dump()
                << std::endl;
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_descriptors: " << e.what() << "\n";
  return 1;
}
