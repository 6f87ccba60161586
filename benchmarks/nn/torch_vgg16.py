#!/usr/bin/env python3
"""PyTorch peer of bench_vgg16: the same VGG16 (configuration D, optional
batch norm, 512*width head with ReLU and dropout 0.5, He-normal init) or,
with --arch resnet50, the same ResNet50 (nn/models/resnet50.hpp: a 3 x 3
stride-1 stem without max-pool, bottlenecks 3-4-6-3 with the stride on the
3 x 3 and 1 x 1 projections, biased convolutions, global average pooling,
VGG16's head) on N x C x 32 x 32 inputs, 8 classes, SGD with momentum 0.9
and weight decay 5e-4. Prints one JSON line per (mode, width) with the median seconds of a
training step (forward, cross-entropy, backward, update) and of an
evaluation-mode forward pass, like bench_vgg16."""

import argparse
import json
import statistics
import time

import torch
from torch import nn

BLOCKS = [(2, 64), (2, 128), (3, 256), (3, 512), (3, 512)]


def scaled(base, width):
    return max(8, round(base * width))


def vgg16(width, batch_norm, in_channels, size=32, classes=8, dropout=0.5):
    layers = []
    c = in_channels
    for convs, base in BLOCKS:
        k = scaled(base, width)
        for _ in range(convs):
            layers.append(nn.Conv2d(c, k, 3, padding=1))
            if batch_norm:
                layers.append(nn.BatchNorm2d(k))
            layers.append(nn.ReLU())
            c = k
        layers.append(nn.MaxPool2d(2))
    side = size // 32
    return he_init(nn.Sequential(*layers, *head(c * side * side, width, classes, dropout)))


def head(features, width, classes, dropout):
    hidden = scaled(512, width)
    return [nn.Flatten(), nn.Linear(features, hidden), nn.ReLU(), nn.Dropout(dropout),
            nn.Linear(hidden, hidden), nn.ReLU(), nn.Dropout(dropout), nn.Linear(hidden, classes)]


def he_init(model):
    for m in model.modules():
        if isinstance(m, (nn.Conv2d, nn.Linear)):
            nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
            nn.init.zeros_(m.bias)
    return model


class Bottleneck(nn.Module):
    def __init__(self, c, mid, out, stride):
        super().__init__()
        self.main = nn.Sequential(
            nn.Conv2d(c, mid, 1), nn.BatchNorm2d(mid), nn.ReLU(),
            nn.Conv2d(mid, mid, 3, stride=stride, padding=1), nn.BatchNorm2d(mid), nn.ReLU(),
            nn.Conv2d(mid, out, 1), nn.BatchNorm2d(out))
        self.shortcut = (nn.Sequential(nn.Conv2d(c, out, 1, stride=stride), nn.BatchNorm2d(out))
                         if stride != 1 or c != out else nn.Identity())

    def forward(self, x):
        return torch.relu(self.main(x) + self.shortcut(x))


STAGES = [(3, 64), (4, 128), (6, 256), (3, 512)]


def resnet50(width, in_channels, classes=8, dropout=0.5):
    stem = scaled(64, width)
    layers = [nn.Conv2d(in_channels, stem, 3, padding=1), nn.BatchNorm2d(stem), nn.ReLU()]
    c = stem
    for s, (blocks, base) in enumerate(STAGES):
        mid, out = scaled(base, width), scaled(4 * base, width)
        for b in range(blocks):
            layers.append(Bottleneck(c, mid, out, 2 if s > 0 and b == 0 else 1))
            c = out
    layers.append(nn.AdaptiveAvgPool2d(1))
    return he_init(nn.Sequential(*layers, *head(c, width, classes, dropout)))


def time_steps(step, warmup, iterations, sync):
    for _ in range(warmup):
        step()
    sync()
    seconds = []
    for _ in range(iterations):
        t0 = time.perf_counter()
        step()
        sync()
        seconds.append(time.perf_counter() - t0)
    return seconds


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--arch", choices=["vgg16", "resnet50"], default="vgg16")
    parser.add_argument("--widths", type=float, nargs="+", default=[1.0, 0.5, 0.25])
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--channels", type=int, default=50, help="input channels, as bench_vgg16's")
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--iterations", type=int, default=3)
    parser.add_argument("--no-batch-norm", action="store_true")
    parser.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    parser.add_argument("--threads", type=int, default=0, help="CPU threads (0: torch default)")
    parser.add_argument("--round", type=int, default=1, help="the caller's round, copied into every line")
    args = parser.parse_args()
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    # Plain fp32, as the OpenCL side computes: no TF32 in cuDNN's convolutions
    # or in matrix products.
    torch.backends.cudnn.allow_tf32 = False
    torch.backends.cuda.matmul.allow_tf32 = False
    device = torch.device(args.device)
    sync = torch.cuda.synchronize if device.type == "cuda" else (lambda: None)
    torch.manual_seed(1)
    print(json.dumps({"bench": args.arch, "kind": "setup", "path": "torch", "torch": torch.__version__,
                      "device": args.device, "threads": torch.get_num_threads(), "tf32": False,
                      "batch": args.batch, "channels": args.channels, "batch_norm": not args.no_batch_norm}), flush=True)
    for width in args.widths:
        if args.arch == "vgg16":
            model = vgg16(width, not args.no_batch_norm, args.channels).to(device)
        else:
            model = resnet50(width, args.channels).to(device)
        x = torch.rand(args.batch, args.channels, 32, 32, device=device) * 2 - 1
        labels = torch.arange(args.batch, device=device) % 8
        opt = torch.optim.SGD(model.parameters(), lr=1e-3, momentum=0.9, weight_decay=5e-4)
        loss_fn = nn.CrossEntropyLoss()

        def train_step():
            opt.zero_grad(set_to_none=True)
            loss_fn(model(x), labels).backward()
            opt.step()

        def infer_step():
            with torch.no_grad():
                model(x).cpu()

        model.train()
        train = time_steps(train_step, args.warmup, args.iterations, sync)
        model.eval()
        infer = time_steps(infer_step, args.warmup, args.iterations, sync)
        params = sum(p.numel() for p in model.parameters())
        for mode, seconds in (("train", train), ("inference", infer)):
            m = statistics.median(seconds)
            print(json.dumps({"bench": args.arch, "path": "torch", "mode": mode, "width": width,
                              "batch": args.batch, "round": args.round, "parameters": params, "median_s": m,
                              "min_s": min(seconds), "samples_per_s": args.batch / m}), flush=True)


if __name__ == "__main__":
    main()
