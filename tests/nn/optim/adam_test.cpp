#include "nn/optim/adam.hpp"

#include "nn/optim/reference/adam_reference.hpp"
#include "tests/nn/nn_test_support.hpp"

using namespace patchseg::nn;
using namespace patchseg::nn::testing;

TEST_CASE("adam matches the reference over steps", "[nn][adam]") {
  const OpDescription& op = adam_description();
  const AdamOptions options{0.01f, 0.9f, 0.999f, 1e-8f};
  std::uint64_t seed = 1800;
  for (const OpCase& s : op.cases) {
    const std::string label = op.name + " " + s.str();
    Adam adam(device(), options);
    std::vector<Parameter> params(s.n);
    std::vector<std::vector<double>> w(s.n), m(s.n, std::vector<double>(s.c, 0.0)), v = m;
    std::vector<Parameter*> pointers;
    for (int p = 0; p < s.n; ++p) {
      const auto init = random_values(s.c, -1, 1, ++seed);
      params[p] = {"p" + std::to_string(p), make_tensor(Shape{s.c}, init), Tensor(device(), Shape{s.c})};
      w[p] = to_double(init);
      pointers.push_back(&params[p]);
    }
    for (std::uint64_t step = 1; step <= 3; ++step) {
      for (int p = 0; p < s.n; ++p) {
        const auto g = random_values(s.c, -1, 1, ++seed);
        params[p].grad.upload(g);
        reference::adam_step(w[p], to_double(g), m[p], v[p], step, options.learning_rate, options.beta1, options.beta2,
                             options.epsilon);
      }
      adam.step(pointers);
    }
    CHECK(adam.steps() == 3);
    for (int p = 0; p < s.n; ++p) {
      check_close(label + " weights", params[p].value.download(), w[p], op.forward);
      const Adam::Moments moments = adam.moments(params[p]);
      check_close(label + " mean", moments.mean, m[p], op.forward);
      check_close(label + " square", moments.square, v[p], op.forward);
    }
  }
}

TEST_CASE("adam: the first step moves each weight by the rate against its gradient's sign", "[nn][adam]") {
  Adam adam(device(), AdamOptions{0.5f, 0.9f, 0.999f, 1e-8f});
  Parameter p{"w", make_tensor(Shape{3}, {1.0f, 2.0f, -4.0f}), make_tensor(Shape{3}, {2.0f, -0.01f, 1.0f})};
  adam.step({&p});
  const std::vector<float> w = p.value.download();
  CHECK(w[0] == Approx(0.5f));
  CHECK(w[1] == Approx(2.5f));
  CHECK(w[2] == Approx(-4.5f));
}

TEST_CASE("adam: resumed moments continue the same run", "[nn][adam]") {
  const auto grad = random_values(7, -1, 1, 77);
  Parameter a{"a", make_tensor(Shape{7}, random_values(7, -1, 1, 78)), make_tensor(Shape{7}, grad)};
  Parameter b{"b", make_tensor(Shape{7}, a.value.download()), make_tensor(Shape{7}, grad)};
  Adam first(device());
  first.step({&a});
  Adam resumed(device());
  resumed.set_moments(b, first.moments(a));
  resumed.set_steps(first.steps());
  b.value.upload(a.value.download());
  first.step({&a});
  resumed.step({&b});
  CHECK(a.value.download() == b.value.download());
  CHECK_THROWS_AS(resumed.set_moments(b, Adam::Moments{{1.0f}, {1.0f}}), patchseg::Error);
}
