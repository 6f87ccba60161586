#include "nn/models/diffusion_net.hpp"

#include <cmath>

#include "host/cl/cl_check.hpp"
#include "host/core/error.hpp"

namespace patchseg::nn {
namespace {

std::vector<float> log_spaced_times(int count, float first, float last) {
  std::vector<float> times(count);
  for (int c = 0; c < count; ++c) {
    const double s = count == 1 ? 0.0 : static_cast<double>(c) / (count - 1);
    times[c] = static_cast<float>(first * std::pow(static_cast<double>(last) / first, s));
  }
  return times;
}

void check_options(const DiffusionNetOptions& o) {
  if (o.input_features <= 0 || o.width <= 0 || o.blocks <= 0 || o.classes <= 0)
    throw Error("diffusion network: sizes must be positive (" + describe(o) + ")");
  if (!(o.min_initial_time > 0 && o.max_initial_time >= o.min_initial_time))
    throw Error("diffusion network: initial times need 0 < first <= last");
  if (o.correct_input_probabilities && (o.input_features < o.classes || !(o.probability_floor > 0)))
    throw Error("diffusion network: correcting input probabilities needs the " + std::to_string(o.classes) +
                " classes among the first input features and a positive floor");
}

}  // namespace

std::string describe(const DiffusionNetOptions& o) {
  return "diffusion_net features " + std::to_string(o.input_features) + " width " + std::to_string(o.width) +
         " blocks " + std::to_string(o.blocks) + " classes " + std::to_string(o.classes) +
         (o.correct_input_probabilities ? " correcting its input probabilities" : "");
}

// One residual block: y = x + mlp2(relu(mlp1([x, diffusion(x)]))).
struct DiffusionNet::Block {
  Block(cl::DeviceContext& context, const DiffusionNetOptions& o, std::uint64_t seed)
      : diffusion(context, log_spaced_times(o.width, o.min_initial_time, o.max_initial_time)),
        mlp1(context, 2 * o.width, o.width, seed),
        relu(context),
        mlp2(context, o.width, o.width, seed + 1),
        concat(context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_concat_columns")),
        split(context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_split_columns")),
        add(context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_add")) {}

  void enqueue_add(cl::DeviceContext& context, const Tensor& a, const Tensor& b, Tensor& out) {
    PATCHSEG_CL_CHECK(add.setArg(0, a.handle()));
    PATCHSEG_CL_CHECK(add.setArg(1, b.handle()));
    PATCHSEG_CL_CHECK(add.setArg(2, out.handle()));
    PATCHSEG_CL_CHECK(add.setArg(3, static_cast<int>(out.size())));
    context.enqueue_1d(add, out.size());
  }

  const Tensor& forward(cl::DeviceContext& context, const Tensor& x, Mode mode) {
    const int rows = x.shape().n, width = x.shape().c;
    const Tensor& diffused = diffusion.forward(x, mode);
    joined.ensure(context, Shape{rows, 2 * width, 1, 1});
    PATCHSEG_CL_CHECK(concat.setArg(0, x.handle()));
    PATCHSEG_CL_CHECK(concat.setArg(1, diffused.handle()));
    PATCHSEG_CL_CHECK(concat.setArg(2, joined.handle()));
    PATCHSEG_CL_CHECK(concat.setArg(3, rows));
    PATCHSEG_CL_CHECK(concat.setArg(4, width));
    PATCHSEG_CL_CHECK(concat.setArg(5, width));
    context.enqueue_1d(concat, joined.size());
    const Tensor& update = mlp2.forward(relu.forward(mlp1.forward(joined, mode), mode), mode);
    output.ensure(context, x.shape());
    enqueue_add(context, x, update, output);
    return output;
  }

  const Tensor& backward(cl::DeviceContext& context, const Tensor& dy) {
    const int rows = dy.shape().n, width = dy.shape().c;
    const Tensor& joined_grad = mlp1.backward(relu.backward(mlp2.backward(dy)));
    direct_grad.ensure(context, dy.shape());
    diffused_grad.ensure(context, dy.shape());
    PATCHSEG_CL_CHECK(split.setArg(0, joined_grad.handle()));
    PATCHSEG_CL_CHECK(split.setArg(1, direct_grad.handle()));
    PATCHSEG_CL_CHECK(split.setArg(2, diffused_grad.handle()));
    PATCHSEG_CL_CHECK(split.setArg(3, rows));
    PATCHSEG_CL_CHECK(split.setArg(4, width));
    PATCHSEG_CL_CHECK(split.setArg(5, width));
    context.enqueue_1d(split, joined_grad.size());
    const Tensor& through_diffusion = diffusion.backward(diffused_grad);
    // dx = dy (the residual) + the direct half of [x, diffusion(x)] + through the diffusion.
    input_grad.ensure(context, dy.shape());
    enqueue_add(context, dy, direct_grad, input_grad);
    enqueue_add(context, input_grad, through_diffusion, input_grad);
    return input_grad;
  }

  SpectralDiffusion diffusion;
  Linear mlp1;
  Relu relu;
  Linear mlp2;
  Tensor joined, output, direct_grad, diffused_grad, input_grad;
  ::cl::Kernel concat, split, add;
};

DiffusionNet::DiffusionNet(cl::DeviceContext& context, const DiffusionNetOptions& options)
    : context_(&context),
      options_((check_options(options), options)),
      first_(context, options.input_features, options.width, options.seed),
      last_(context, options.width, options.classes, options.seed + 1) {
  for (int b = 0; b < options.blocks; ++b)
    blocks_.push_back(std::make_unique<Block>(context, options, options.seed + 2 + 2 * static_cast<std::uint64_t>(b)));
  if (options.correct_input_probabilities) {
    last_.weight().value.fill(0.0f);
    add_log_inputs_ = context.kernel("nn/spectral_diffusion.cl", "spectral_diffusion_add_log_inputs");
  }
}

DiffusionNet::~DiffusionNet() = default;

void DiffusionNet::set_operator(const Tensor& basis, const Tensor& eigenvalues, const Tensor& mass) {
  for (auto& block : blocks_) block->diffusion.set_operator(basis, eigenvalues, mass);
}

const Tensor& DiffusionNet::forward(const Tensor& input, Mode mode) {
  const Tensor* h = &first_.forward(input, mode);
  for (auto& block : blocks_) h = &block->forward(*context_, *h, mode);
  const Tensor& logits = last_.forward(*h, mode);
  if (options_.correct_input_probabilities) {
    const int rows = input.shape().n;
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(0, logits.handle()));
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(1, input.handle()));
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(2, rows));
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(3, options_.classes));
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(4, options_.input_features));
    PATCHSEG_CL_CHECK(add_log_inputs_.setArg(5, options_.probability_floor));
    context_->enqueue_1d(add_log_inputs_, static_cast<std::size_t>(rows) * options_.classes);
  }
  return logits;
}

void DiffusionNet::backward(const Tensor& logits_grad) {
  const Tensor* g = &last_.backward(logits_grad);
  for (auto it = blocks_.rbegin(); it != blocks_.rend(); ++it) g = &(*it)->backward(*context_, *g);
  first_.backward(*g);
}

std::vector<std::pair<std::string, Parameter*>> DiffusionNet::named_parameters() {
  std::vector<std::pair<std::string, Parameter*>> named;
  const auto add = [&named](const std::string& prefix, Layer& layer) {
    for (Parameter* p : layer.parameters()) named.emplace_back(prefix + "." + p->name, p);
  };
  add("first", first_);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const std::string prefix = "block" + std::to_string(b);
    add(prefix + ".diffusion", blocks_[b]->diffusion);
    add(prefix + ".mlp1", blocks_[b]->mlp1);
    add(prefix + ".mlp2", blocks_[b]->mlp2);
  }
  add("last", last_);
  return named;
}

std::vector<Parameter*> DiffusionNet::parameters() {
  std::vector<Parameter*> all;
  for (const auto& [name, p] : named_parameters()) all.push_back(p);
  return all;
}

void DiffusionNet::clamp_times() {
  for (auto& block : blocks_) block->diffusion.clamp_times();
}

}  // namespace patchseg::nn
