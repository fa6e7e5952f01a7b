#!/usr/bin/env python3
"""Trains LaFlector's occupancy-image leg network (PeTra-style U-Net) and
exports it to ONNX for detection::CnnDetector (OpenCV DNN).

Input: the folder `laflector-train --detector cnn` exports (--cnn-data) (inputs.bits, targets.bits,
index.csv, size.txt). Trains on the rows whose split is `train` only, reports
pixel figures on the `test` rows, writes the ONNX model, a reference
input/output pair for the C++ equality test, and a model card.

Needs Debian's python3-torch (scripts/packages-train.txt); run it with
/usr/bin/python3 (the system interpreter that package installs into).
Deterministic: fixed seeds, a fixed number of steps, torch deterministic
algorithms, fixed thread count.
"""
import argparse
import csv
import os
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F


def conv_block(cin, cout):
    return nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.ReLU(inplace=True),
                         nn.Conv2d(cout, cout, 3, padding=1), nn.ReLU(inplace=True))


class LegUNet(nn.Module):
    """Three-level U-Net: 1 -> c -> 2c -> 4c, transposed-conv upsampling,
    skip connections by concatenation, one sigmoid output channel. Fully
    convolutional: any H, W that are multiples of 4."""

    def __init__(self, c=8):
        super().__init__()
        self.enc1 = conv_block(1, c)
        self.enc2 = conv_block(c, 2 * c)
        self.enc3 = conv_block(2 * c, 4 * c)
        self.up2 = nn.ConvTranspose2d(4 * c, 2 * c, 2, stride=2)
        self.dec2 = conv_block(4 * c, 2 * c)
        self.up1 = nn.ConvTranspose2d(2 * c, c, 2, stride=2)
        self.dec1 = conv_block(2 * c, c)
        self.head = nn.Conv2d(c, 1, 1)

    def logits(self, x):
        e1 = self.enc1(x)
        e2 = self.enc2(F.max_pool2d(e1, 2))
        e3 = self.enc3(F.max_pool2d(e2, 2))
        d2 = self.dec2(torch.cat([self.up2(e3), e2], 1))
        d1 = self.dec1(torch.cat([self.up1(d2), e1], 1))
        return self.head(d1)

    def forward(self, x):
        return torch.sigmoid(self.logits(x))


def load(folder):
    h, w, res = open(os.path.join(folder, "size.txt")).read().split()
    h, w = int(h), int(w)
    with open(os.path.join(folder, "index.csv")) as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    per = h * w // 8
    x = np.fromfile(os.path.join(folder, "inputs.bits"), dtype=np.uint8).reshape(n, per)
    y = np.fromfile(os.path.join(folder, "targets.bits"), dtype=np.uint8).reshape(n, per)
    return rows, x, y, h, w, float(res)


def unpack(bits, h, w):
    return np.unpackbits(bits, axis=-1).reshape(bits.shape[0], h, w)


def dihedral(a, k):
    """One of the 8 rotations/flips of the square pixel grid (exact on pixels)."""
    a = np.rot90(a, k % 4, axes=(-2, -1))
    return a[..., ::-1] if k >= 4 else a


def loss_fn(logits, target, pos_weight):
    bce = F.binary_cross_entropy_with_logits(logits, target, pos_weight=torch.tensor(pos_weight))
    p = torch.sigmoid(logits)
    inter = (p * target).sum()
    dice = 1 - (2 * inter + 1) / (p.sum() + target.sum() + 1)
    return bce + dice


def pixel_figures(model, x_bits, y_bits, h, w, batch=16):
    tp = fp = fn = 0
    with torch.no_grad():
        for i in range(0, len(x_bits), batch):
            x = torch.from_numpy(unpack(x_bits[i:i + batch], h, w)[:, None].astype(np.float32))
            y = unpack(y_bits[i:i + batch], h, w)[:, None] > 0
            p = model(x).numpy() > 0.5
            tp += int((p & y).sum()); fp += int((p & ~y).sum()); fn += int((~p & y).sum())
    prec = tp / max(1, tp + fp); rec = tp / max(1, tp + fn)
    return prec, rec, 2 * prec * rec / max(1e-9, prec + rec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", required=True, help="folder exported by laflector-train --detector cnn (--cnn-data)")
    ap.add_argument("--out", required=True, help="ONNX model to write (e.g. maps/models/petra_cnn.onnx)")
    ap.add_argument("--reference", help="folder for the C++ test's reference input/output (tests/data/cnn)")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--crop", type=int, default=64, help="training crop size [px], multiple of 4")
    ap.add_argument("--channels", type=int, default=8)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--pos-weight", type=float, default=3.0)
    ap.add_argument("--threads", type=int, default=1,
                    help="torch threads (1 is fastest on a loaded 2-core machine)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--test-stride", type=int, default=8, help="score every n-th held-out image")
    ap.add_argument("--weights", default="person_following_outdoor=0.4,two_lasers_walkers=0.2,sim=0.4",
                    help="sampling weight per source (sim = every simulated scene)")
    args = ap.parse_args()

    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    torch.set_num_threads(args.threads)
    torch.use_deterministic_algorithms(True)

    t_start = time.time()
    rows, xb, yb, h, w, res = load(args.data)
    train = [i for i, r in enumerate(rows) if r["split"] == "train"]
    test = [i for i, r in enumerate(rows) if r["split"] == "test"]
    group = lambda r: "sim" if r["source"].startswith("sim_") else r["source"]
    weights = dict(kv.split("=") for kv in args.weights.split(","))
    pools = {}
    for i in train:
        pools.setdefault(group(rows[i]), []).append(i)
    names = sorted(pools)
    probs = np.array([float(weights.get(n, 0)) for n in names]); probs /= probs.sum()
    print(f"data: {len(rows)} images {h}x{w} at {res} m; train {len(train)} "
          + ", ".join(f"{n} {len(pools[n])}" for n in names) + f"; test {len(test)}", flush=True)

    model = LegUNet(args.channels)
    nparams = sum(p.numel() for p in model.parameters())
    print(f"model: LegUNet c={args.channels}, {nparams} parameters", flush=True)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.steps, pct_start=0.1)
    c = args.crop
    for step in range(args.steps):
        src = rng.choice(len(names), size=args.batch, p=probs)
        idx = [pools[names[s]][rng.integers(len(pools[names[s]]))] for s in src]
        xs = unpack(xb[idx], h, w); ys = unpack(yb[idx], h, w)
        bx = np.empty((args.batch, 1, c, c), np.float32); by = np.empty_like(bx)
        for k in range(args.batch):
            # A crop around a leg pixel most of the time, anywhere otherwise.
            legs = np.argwhere(ys[k])
            if len(legs) and rng.random() < 0.8:
                r, q = legs[rng.integers(len(legs))]
                r0 = int(np.clip(r - rng.integers(c // 8, c - c // 8), 0, h - c))
                q0 = int(np.clip(q - rng.integers(c // 8, c - c // 8), 0, w - c))
            else:
                r0 = int(rng.integers(0, h - c + 1)); q0 = int(rng.integers(0, w - c + 1))
            t = int(rng.integers(8))
            bx[k, 0] = dihedral(xs[k, r0:r0 + c, q0:q0 + c], t)
            by[k, 0] = dihedral(ys[k, r0:r0 + c, q0:q0 + c], t)
        loss = loss_fn(model.logits(torch.from_numpy(bx)), torch.from_numpy(by), args.pos_weight)
        opt.zero_grad(); loss.backward(); opt.step(); sched.step()
        if step % 100 == 0 or step == args.steps - 1:
            print(f"step {step} loss {loss.item():.4f} ({time.time() - t_start:.0f} s)", flush=True)

    model.eval()
    train_minutes = (time.time() - t_start) / 60
    figures = {}
    for name in ("person_following_outdoor", "two_lasers_walkers"):
        sel = [i for i in test if rows[i]["source"] == name][::args.test_stride]
        figures[name] = pixel_figures(model, xb[sel], yb[sel], h, w)
        print("test %s (%d images): pixel precision %.3f recall %.3f F1 %.3f" % ((name, len(sel)) + figures[name]))

    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    dummy = torch.zeros(1, 1, h, w)
    torch.onnx.export(model, dummy, args.out, opset_version=11, input_names=["occupancy"],
                      output_names=["leg_probability"],
                      dynamic_axes={"occupancy": {2: "height", 3: "width"}, "leg_probability": {2: "height", 3: "width"}})
    print(f"wrote {args.out} ({os.path.getsize(args.out)} bytes)")

    if args.reference:
        # A 64 x 96 window of the first person_following test image: the C++
        # test runs the ONNX file on it and compares with PyTorch's output.
        os.makedirs(args.reference, exist_ok=True)
        k = [i for i in test if rows[i]["source"] == "person_following_outdoor"][0]
        full = unpack(xb[k:k + 1], h, w)[0]
        legs = np.argwhere(unpack(yb[k:k + 1], h, w)[0])
        r, q = legs[len(legs) // 2] if len(legs) else (h // 2, w // 2)
        r0 = int(np.clip(r - 32, 0, h - 64)); q0 = int(np.clip(q - 48, 0, w - 96))
        ref_in = full[r0:r0 + 64, q0:q0 + 96].astype(np.float32)
        with torch.no_grad():
            ref_out = model(torch.from_numpy(ref_in[None, None])).numpy()[0, 0]
        ref_in.astype("<f4").tofile(os.path.join(args.reference, "reference_input_64x96.f32"))
        ref_out.astype("<f4").tofile(os.path.join(args.reference, "reference_output_64x96.f32"))
        print(f"wrote reference pair into {args.reference} (max probability {ref_out.max():.3f})")

    card = os.path.splitext(args.out)[0] + ".txt"
    listing = open(os.path.join(args.data, "listing.txt")).read() if os.path.exists(
        os.path.join(args.data, "listing.txt")) else ""
    with open(card, "w") as f:
        f.write(f"""LaFlector occupancy-image leg network (PeTra-style U-Net), ONNX opset 11
model: LegUNet c={args.channels}, {nparams} parameters; input 1x1xHxW occupancy (0/1, {res} m per pixel,
  H and W multiples of 4), output 1x1xHxW leg probability (sigmoid)
trained with: /usr/bin/python3 scripts/train_cnn.py --data DATA --out {args.out}{' --reference ' + args.reference if args.reference else ''} --steps {args.steps} --batch {args.batch} --crop {args.crop} --channels {args.channels} --lr {args.lr} --pos-weight {args.pos_weight} --threads {args.threads} --seed {args.seed} --weights {args.weights}
  run by: build/bin/laflector-train --detector cnn --data ../shared/data --cnn-data DATA (exports DATA first)
training time: {train_minutes:.1f} min on {args.threads} CPU thread(s) (torch {torch.__version__})
data (split column of DATA/index.csv; only 'train' rows were used):
  two_lasers_walkers.bag, both lasers, labelled scans in the first 60% of each label file's labelled time span -> train, rest -> test
  person_following_outdoor.bag.zip, labelled scans: first 50% by stamp -> train, last 50% -> test
  simulated scenes (laflector-sim scenarios, leg-height sensors): train only
{listing}held-out pixel figures (threshold 0.5, every {args.test_stride}th test image):
""")
        for name, (p, r, f1) in figures.items():
            f.write(f"  {name} test: precision {p:.3f} recall {r:.3f} F1 {f1:.3f}\n")
    print(f"wrote {card}; total {(time.time() - t_start) / 60:.1f} min")


if __name__ == "__main__":
    sys.exit(main())
