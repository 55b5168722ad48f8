#!/usr/bin/env python3
"""Times F3Loc's own CPU filter functions at the shapes `floc bench-core` uses, so that the two
can be compared in one sitting on one machine.

  scripts/bench_reference_core.py --f3loc PATH [--threads 1] [--repeats 20] [--json]

PATH is a clone of github.com/felix-ch/f3loc (its utils/localization_utils.py is imported as
is). Timed: `localize` (the ray likelihood volume, 200 x 250 cells x 36 orientations, 11 rays,
lambda 40) and `transit` (the motion update with the tracking settings of floc's
TrackingMotionOptions: sigmas 0.1, 7 x 7 translation and 7 rotation kernels, 0.1 m cells),
medians over --repeats calls after one warm-up call, at --threads torch threads.
Needs python3-torch, python3-numpy and python3-scipy (Debian packages); optional, never used
by the build or the tests.
"""
import argparse
import importlib.util
import json
import os
import statistics
import sys
import time


def load_reference(path):
    module_path = os.path.join(path, "utils", "localization_utils.py")
    if not os.path.isfile(module_path):
        sys.exit(f"bench_reference_core: {module_path} not found (--f3loc takes a clone of "
                 "github.com/felix-ch/f3loc)")
    spec = importlib.util.spec_from_file_location("f3loc_localization_utils", module_path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def median_ms(fn, repeats):
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--f3loc", required=True, help="clone of felix-ch/f3loc")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.threads < 1 or args.repeats < 1:
        sys.exit("bench_reference_core: --threads and --repeats must be >= 1")

    import torch

    torch.set_num_threads(args.threads)
    ref = load_reference(args.f3loc)
    gen = torch.Generator().manual_seed(3)
    rows, cols, orientations = 200, 250, 36
    desdf = 0.5 + 7.5 * torch.rand((rows, cols, orientations), generator=gen)
    rays = 0.5 + 3.5 * torch.rand((11,), generator=gen)
    like_ms = median_ms(lambda: ref.localize(desdf, rays, return_np=False, lambd=40),
                        args.repeats)

    prob_vol = torch.rand((rows, cols, orientations), generator=gen)
    prob_vol = prob_vol / prob_vol.sum()
    transition = torch.tensor([0.12, -0.03, 0.08])
    motion_ms = median_ms(lambda: ref.transit(prob_vol, transition, sig_o=0.1, sig_x=0.1,
                                              sig_y=0.1, tsize=7, rsize=7, resolution=0.1),
                          args.repeats)
    result = {
        "threads": args.threads,
        "repeats": args.repeats,
        "torch": torch.__version__,
        "shape": [rows, cols, orientations],
        "rays": 11,
        "likelihood_ms": like_ms,
        "motion_update_ms": motion_ms,
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"F3Loc reference, torch {torch.__version__}, {args.threads} thread(s), "
              f"medians of {args.repeats}:")
        print(f"  likelihood volume {rows} x {cols} x {orientations}, 11 rays: {like_ms:.2f} ms")
        print(f"  motion update 7 x 7 x 7: {motion_ms:.2f} ms")


if __name__ == "__main__":
    main()
