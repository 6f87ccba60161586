#include "nn/tensor.hpp"

#include "nn/gemm.hpp"
#include "nn/init.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("Tensor shapes, uploads, reshape and ensure", "[nn][tensor]") {
  const Shape s{2, 3, 4, 5};
  CHECK(s.count() == 120);
  CHECK(s.sample_size() == 60);
  CHECK(s.str() == "2x3x4x5");
  const auto values = random_values(120, -1, 1, 1);
  Tensor t = make_tensor(s, values);
  CHECK(t.download() == values);
  t.reshape(Shape{6, 20, 1, 1});
  CHECK(t.shape() == Shape{6, 20, 1, 1});
  CHECK(t.download() == values);
  CHECK_THROWS_AS(t.reshape(Shape{7, 20, 1, 1}), patchseg::Error);
  CHECK_THROWS_AS(Tensor(device(), Shape{-1, 2, 1, 1}), patchseg::Error);
  CHECK_THROWS_AS(t.upload(std::vector<float>(119)), patchseg::Error);
  t.ensure(device(), Shape{2, 60, 1, 1});  // same count: kept
  CHECK(t.download() == values);
  t.ensure(device(), Shape{1, 1, 1, 1});
  CHECK(t.size() == 1);
  CHECK_THROWS_AS(require_shape(Shape{1, 2, 3, 4}, Shape{1, 2, 3, 5}, "x"), patchseg::Error);
}

TEST_CASE("gemm matches a double loop for every transpose combination", "[nn][gemm]") {
  struct Dims {
    int m, n, k;
  };
  std::uint64_t seed = 900;
  for (const Dims d : {Dims{1, 1, 1}, Dims{7, 13, 5}, Dims{65, 3, 67}, Dims{2, 129, 31}}) {
    for (Transpose ta : {Transpose::kNo, Transpose::kYes}) {
      for (Transpose tb : {Transpose::kNo, Transpose::kYes}) {
        const auto a = random_values(static_cast<std::size_t>(d.m) * d.k, -1, 1, ++seed);
        const auto b = random_values(static_cast<std::size_t>(d.k) * d.n, -1, 1, ++seed);
        const auto c0 = random_values(static_cast<std::size_t>(d.m) * d.n, -1, 1, ++seed);
        const std::size_t lda = ta == Transpose::kNo ? d.k : d.m;
        const std::size_t ldb = tb == Transpose::kNo ? d.n : d.k;
        patchseg::cl::Buffer<float> da(device(), a), db(device(), b), dc(device(), c0);
        gemm(ta, tb, d.m, d.n, d.k, 0.5f, da, lda, db, ldb, 2.0f, dc, d.n);
        std::vector<double> want(c0.size());
        for (int i = 0; i < d.m; ++i)      // row of C
          for (int j = 0; j < d.n; ++j) {  // column of C
            double sum = 0;
            for (int p = 0; p < d.k; ++p) {  // inner
              const double av = ta == Transpose::kNo ? a[i * lda + p] : a[p * lda + i];
              const double bv = tb == Transpose::kNo ? b[p * ldb + j] : b[j * ldb + p];
              sum += av * bv;
            }
            want[i * d.n + j] = 0.5 * sum + 2.0 * c0[i * d.n + j];
          }
        check_close("gemm m=" + std::to_string(d.m) + " n=" + std::to_string(d.n) + " k=" + std::to_string(d.k) +
                        " ta=" + std::to_string(int(ta)) + " tb=" + std::to_string(int(tb)),
                    dc.read(), want, tolerances::kDeviceFloat);
      }
    }
  }
}

TEST_CASE("gemm checks its arguments before enqueueing", "[nn][gemm]") {
  patchseg::cl::Buffer<float> a(device(), 6), b(device(), 6), c(device(), 4);
  CHECK_NOTHROW(gemm(Transpose::kNo, Transpose::kNo, 2, 2, 3, 1, a, 3, b, 2, 0, c, 2));
  CHECK_THROWS_AS(gemm(Transpose::kNo, Transpose::kNo, 2, 2, 4, 1, a, 4, b, 2, 0, c, 2),
                  patchseg::Error);  // A too small
  CHECK_THROWS_AS(gemm(Transpose::kNo, Transpose::kNo, 2, 2, 3, 1, a, 2, b, 2, 0, c, 2),
                  patchseg::Error);  // lda < k
  CHECK_THROWS_AS(gemm(Transpose::kNo, Transpose::kNo, 2, 3, 3, 1, a, 3, b, 3, 0, c, 3),
                  patchseg::Error);  // C too small
}

TEST_CASE("he_normal is seeded and has the He standard deviation", "[nn][init]") {
  const auto a = he_normal(20000, 50, 3);
  CHECK(a == he_normal(20000, 50, 3));
  CHECK(a != he_normal(20000, 50, 4));
  double sum = 0, sq = 0;
  for (float v : a) {
    sum += v;
    sq += static_cast<double>(v) * v;
  }
  const double mean = sum / a.size();
  const double var = sq / a.size() - mean * mean;
  const double expected = 2.0 / 50;
  // 20000 samples: the mean's standard error is 0.0014, the variance's about 1%.
  CHECK(std::abs(mean) < 0.006);
  CHECK(std::abs(var / expected - 1.0) < 0.05);
  CHECK(he_normal(3, 1, 1).size() == 3);
}
