// Adam (Kingma and Ba 2015) with bias correction folded into the step size:
//   m = beta1 m + (1 - beta1) g,  v = beta2 v + (1 - beta2) g^2
//   w = w - step_size * m / (sqrt(v) + epsilon_hat)
// where the host passes step_size = rate sqrt(1 - beta2^t) / (1 - beta1^t)
// and epsilon_hat = epsilon sqrt(1 - beta2^t) for update t (1-based), which
// equals the textbook form with bias-corrected moments.

__kernel void adam_step(__global float* w, __global const float* g, __global float* m, __global float* v, const int n,
                        const float step_size, const float beta1, const float beta2, const float epsilon_hat) {
  const int i = get_global_id(0);
  if (i >= n) return;
  const float grad = g[i];
  const float mean = beta1 * m[i] + (1.0f - beta1) * grad;
  const float square = beta2 * v[i] + (1.0f - beta2) * grad * grad;
  m[i] = mean;
  v[i] = square;
  w[i] = w[i] - step_size * mean / (sqrt(square) + epsilon_hat);
}
