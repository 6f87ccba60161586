// Stochastic gradient descent with momentum and L2 weight decay (the
// PyTorch formulation):
//   v = momentum * v + (g + weight_decay * w)
//   w = w - learning_rate * v

__kernel void sgd_momentum_step(__global float* w, __global const float* g, __global float* v, const int n,
                                const float learning_rate, const float momentum, const float weight_decay) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const float d = g[i] + weight_decay * w[i];
  const float velocity = momentum * v[i] + d;
  v[i] = velocity;
  w[i] = w[i] - learning_rate * velocity;
}
