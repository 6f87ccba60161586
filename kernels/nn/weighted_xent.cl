// Softmax cross-entropy with a weight per row (nn/layers/weighted_softmax_cross_entropy.hpp);
// the probabilities and row losses come from softmax_xent_forward (softmax_xent.cl).

// loss = sum over r of weight[r] * row_loss[r], in row order by one work-item.
__kernel void weighted_xent_sum(__global const float* row_loss, __global const float* weights, const int rows,
                                __global float* loss) {
  if (get_global_id(0) != 0) return;
  float sum = 0.0f;
  for (int r = 0; r < rows; ++r) sum += weights[r] * row_loss[r];
  loss[0] = sum;
}

// grad[r][k] = weight[r] * (p[r][k] - [k == label[r]]).
__kernel void weighted_xent_backward(__global const float* probabilities, __global const int* labels,
                                     __global const float* weights, const int rows, const int classes,
                                     __global float* grad) {
  const int i = get_global_id(0);
  if (i >= rows * classes) return;
  const int r = i / classes;
  const float target = (i % classes) == labels[r] ? 1.0f : 0.0f;
  grad[i] = weights[r] * (probabilities[i] - target);
}
