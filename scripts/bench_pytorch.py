#!/usr/bin/env python3
"""PyTorch yardstick for `floc bench-models`: the F3Loc single-frame network at the paper's
shape (ResNet-50 to layer4 with dilation in layer4, 640 x 480, 40 columns, batch 4), timed the
same way as floc times its LibTorch copy: forward latency at batch 1 (median of --repeats), and
a training step (forward with the L1 + shape loss, backward, Adam) at batch 4, split into its
parts. Optional interop (python3-torch, python3-torchvision); floc never needs it.

The network follows ../docs (F3Loc's reference, section 4), written here from that description:
conv3x3 2048->128 + BN + ReLU after the trunk, the column query (mean over rows + a 1-D position
code), keys/values with a 2-D position code, Linear projections without bias, softmax(QK^T /
128^2). Weights are random: only time is measured.

  python3 scripts/bench_pytorch.py --threads 2 --repeats 3 --json
  build/floc/cli/floc bench-models --threads 2 --repeats 3 --json     # the LibTorch side
"""
import argparse
import json
import statistics
import sys
import time


def build(torch, torchvision, nn):
    class PositionMlp(nn.Sequential):
        def __init__(self, n_in):
            super().__init__(nn.Linear(n_in, 32), nn.Tanh(), nn.Linear(32, 32), nn.Tanh())

    class MonoNet(nn.Module):
        def __init__(self, channels=128, hypotheses=128):
            super().__init__()
            r = torchvision.models.resnet50(replace_stride_with_dilation=[False, False, True])
            self.trunk = nn.Sequential(r.conv1, r.bn1, r.relu, r.maxpool, r.layer1, r.layer2,
                                       r.layer3, r.layer4)
            self.conv = nn.Sequential(nn.Conv2d(2048, channels, 3, padding=1),
                                      nn.BatchNorm2d(channels), nn.ReLU())
            self.pos_1d, self.pos_2d = PositionMlp(1), PositionMlp(2)
            self.q = nn.Linear(channels + 32, channels, bias=False)
            self.k = nn.Linear(channels + 32, channels, bias=False)
            self.v = nn.Linear(channels + 32, channels, bias=False)
            self.channels = channels
            d = torch.linspace(0.1 ** -0.2, 15.0 ** -0.2, hypotheses) ** (1 / -0.2)
            self.register_buffer("d_vals", d)

        def forward(self, img):
            x = self.conv(self.trunk(img))  # [B, C, fH, fW]
            b, c, fh, fw = x.shape
            px = torch.linspace(0, 1, fw) - 0.5
            py = torch.linspace(0, 1, fh) - 0.5
            query = torch.cat([x.mean(2).permute(0, 2, 1),
                               self.pos_1d(px[:, None])[None].expand(b, fw, 32)], -1)
            grid = torch.stack(torch.meshgrid(py, px, indexing="ij"), -1).reshape(fh * fw, 2)
            kv = torch.cat([x.flatten(2).permute(0, 2, 1),
                            self.pos_2d(grid)[None].expand(b, fh * fw, 32)], -1)
            q, k, v = self.q(query), self.k(kv), self.v(kv)
            w = torch.softmax(q @ k.transpose(1, 2) / (c * c), -1)  # [B, fW, fH*fW]
            prob = torch.softmax(w @ v, -1)
            return (prob * self.d_vals).sum(-1)

    return MonoNet()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--batch", type=int, default=4)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    try:
        import torch
        import torch.nn as nn
        import torchvision
    except ImportError as e:
        print(f"bench_pytorch: needs python3-torch and python3-torchvision ({e})", file=sys.stderr)
        return 2
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    net = build(torch, torchvision, nn)
    out = {"torch": torch.__version__, "threads": torch.get_num_threads(), "shape": "640x480"}

    net.eval()
    with torch.no_grad():
        img = torch.randn(1, 3, 480, 640)
        net(img)  # warm-up
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            net(img)
            times.append((time.perf_counter() - t0) * 1e3)
        out["mono_forward_ms"] = statistics.median(times)

    net.train()
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    img = torch.randn(args.batch, 3, 480, 640)
    gt = torch.rand(args.batch, 40) * 5 + 1
    fwd, bwd, step = [], [], []
    for i in range(args.repeats + 1):  # the first is a warm-up
        t0 = time.perf_counter()
        opt.zero_grad()
        pred = net(img)
        loss = (pred - gt).abs().mean() + (1 - nn.functional.cosine_similarity(pred, gt, -1).mean())
        loss.item()
        t1 = time.perf_counter()
        loss.backward()
        t2 = time.perf_counter()
        opt.step()
        t3 = time.perf_counter()
        if i:
            fwd.append((t1 - t0) * 1e3)
            bwd.append((t2 - t1) * 1e3)
            step.append((t3 - t2) * 1e3)
    f, b, o = statistics.median(fwd), statistics.median(bwd), statistics.median(step)
    out.update({"train_batch": args.batch, "train_forward_ms": f, "train_backward_ms": b,
                "train_optimizer_ms": o, "train_step_ms": f + b + o,
                "train_samples_per_s": args.batch * 1e3 / (f + b + o)})
    if args.json:
        print(json.dumps(out))
    else:
        print(f"PyTorch {out['torch']}, {out['threads']} threads, mono 640 x 480: forward "
              f"{out['mono_forward_ms']:.1f} ms; training batch {args.batch}: "
              f"{f + b + o:.1f} ms (forward {f:.1f}, backward {b:.1f}, optimizer {o:.1f}) = "
              f"{out['train_samples_per_s']:.3f} samples/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
