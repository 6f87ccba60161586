#include "nn/optim/sgd.hpp"

#include "nn/optim/reference/sgd_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("sgd with momentum and weight decay matches the reference over steps", "[nn][sgd]") {
  const OpDescription& op = sgd_description();
  const SgdOptions options{0.05f, 0.9f, 1e-2f};
  std::uint64_t seed = 800;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    Sgd sgd(device(), options);
    std::vector<Parameter> params(s.n);
    std::vector<std::vector<double>> w(s.n), v(s.n, std::vector<double>(s.c, 0.0));
    std::vector<Parameter*> pointers;
    for (int p = 0; p < s.n; ++p) {
      const auto init = random_values(s.c, -1, 1, ++seed);
      params[p] = {"p" + std::to_string(p), make_tensor(Shape{s.c}, init), Tensor(device(), Shape{s.c})};
      w[p] = to_double(init);
      pointers.push_back(&params[p]);
    }
    for (int step = 0; step < 3; ++step) {
      for (int p = 0; p < s.n; ++p) {
        const auto g = random_values(s.c, -1, 1, ++seed);
        params[p].grad.upload(g);
        reference::sgd_step(w[p], to_double(g), v[p], options.learning_rate, options.momentum, options.weight_decay);
      }
      sgd.step(pointers);
    }
    for (int p = 0; p < s.n; ++p) {
      check_close(label + " weights", params[p].value.download(), w[p], op.forward);
      check_close(label + " velocity", sgd.velocity(params[p]).download(), v[p], op.forward);
    }
  }
}

TEST_CASE("sgd: one plain step is w - lr * g", "[nn][sgd]") {
  Sgd sgd(device(), SgdOptions{0.5f, 0.0f, 0.0f});
  Parameter p{"w", make_tensor(Shape{3}, {1.0f, 2.0f, -4.0f}), make_tensor(Shape{3}, {2.0f, -2.0f, 1.0f})};
  sgd.step({&p});
  CHECK(p.value.download() == std::vector<float>{0.0f, 3.0f, -4.5f});
}
