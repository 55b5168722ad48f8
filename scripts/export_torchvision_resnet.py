#!/usr/bin/env python3
"""Export a torchvision ResNet's weights for floc (optional; for machines that have torchvision
and its ImageNet weights).

floc reads the plain {name: tensor} dict written here with torch::pickle_load and loads it by
name into its ResNet trunks (`model.trunk_init` in experiments/models/*.yaml). Names are
torchvision's, so nothing is renamed.

  python3 scripts/export_torchvision_resnet.py --arch resnet50 --out weights/resnet50_torchvision.pt
  python3 scripts/export_torchvision_resnet.py --arch resnet50 --from-file resnet50-0676ba61.pth --out ...
"""
import argparse
import os
import sys


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--arch", choices=["resnet18", "resnet34", "resnet50"], default="resnet50")
    parser.add_argument("--from-file", help="a torchvision .pth state dict already on disk (no download)")
    parser.add_argument("--out", required=True, help="output .pt (a plain dict of tensors)")
    args = parser.parse_args()
    try:
        import torch
        import torchvision
    except ImportError as e:
        print(f"export_torchvision_resnet: needs torch and torchvision ({e})", file=sys.stderr)
        return 2
    model = getattr(torchvision.models, args.arch)()
    if args.from_file:
        state = torch.load(args.from_file, map_location="cpu")
        model.load_state_dict(state, strict=True)
    else:
        weights = torchvision.models.get_model_weights(args.arch).DEFAULT  # downloads on first use
        model = getattr(torchvision.models, args.arch)(weights=weights)
    state = {k: v.detach().clone().contiguous() for k, v in model.state_dict().items()}
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    tmp = args.out + ".tmp"
    torch.save(state, tmp)  # a plain dict: torch::pickle_load reads it (an OrderedDict would not load)
    os.replace(tmp, args.out)
    print(f"wrote {len(state)} tensors of {args.arch} to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
