// Softmax with cross-entropy over rows of a rows x classes logit matrix.
// Numerically stable: the row maximum is subtracted before exponentiation and
// the loss is log(sum exp(z - max)) - (z_label - max).

__kernel void softmax_xent_forward(__global const float* logits, __global const int* labels, const int rows,
                                   const int classes,
                                   __global float* probabilities,  // rows x classes
                                   __global float* row_loss) {     // rows
  const int r = get_global_id(0);
  if (r >= rows) return;
  __global const float* z = logits + (size_t)r * classes;
  __global float* p = probabilities + (size_t)r * classes;
  float m = z[0];
  for (int k = 1; k < classes; ++k) m = fmax(m, z[k]);
  float sum = 0.0f;
  for (int k = 0; k < classes; ++k) {
    const float e = exp(z[k] - m);
    p[k] = e;
    sum += e;
  }
  const float inv = 1.0f / sum;
  for (int k = 0; k < classes; ++k) p[k] *= inv;
  row_loss[r] = log(sum) - (z[labels[r]] - m);
}

// Mean of the row losses, summed in row order by one work-item.
__kernel void softmax_xent_mean(__global const float* row_loss, const int rows, __global float* loss) {
  if (get_global_id(0) != 0) return;
  float sum = 0.0f;
  for (int r = 0; r < rows; ++r) sum += row_loss[r];
  loss[0] = sum / (float)rows;
}

// d(mean loss)/dz = (p - onehot(label)) / mean_rows, mean_rows the rows the
// mean is over (rows, or a data-parallel batch's rows on every rank).
__kernel void softmax_xent_backward(__global const float* probabilities, __global const int* labels, const int rows,
                                    const int classes, const int mean_rows, __global float* dz) {
  const int i = get_global_id(0);
  if (i >= rows * classes) return;
  const int r = i / classes;
  const int k = i % classes;
  const float target = (k == labels[r]) ? 1.0f : 0.0f;
  dz[i] = (probabilities[i] - target) / (float)mean_rows;
}
