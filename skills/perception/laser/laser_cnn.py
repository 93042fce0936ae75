"""A small 1-D convolutional leg detector on distance-normalised scan cut-outs (in the spirit
of DROW, Beyer et al. 2016, and DR-SPAAM, Jia et al. 2020), trained here with torch on CPU.

Cut-out (numpy, :func:`cutouts`): around each segment's centroid (range ``r``, bearing
``phi``) the scan is resampled over a fixed metric width :data:`WIDTH_M` at that range
(bearings ``phi +- atan(W / 2r)``) into :data:`POINTS` bins; each bin averages
:data:`SUBSAMPLES` nearest-beam samples (close up many beams fall in a bin, far away one
beam fills several). Two channels: the range minus ``r``, clipped to ``[-DEPTH_M, DEPTH_M]``
and divided by ``DEPTH_M`` (an invalid beam reads ``+1``: nothing within the depth), and
the share of invalid beams (no return, error codes) in the bin. The same person therefore
gives the same cut-out at any range. The network also sees the segment's context features
(:mod:`.laser_context`, standardised with the training set's mean and spread, stored with
the weights).

Network: three blocks of two convolutions (32, 64, 64 channels, kernel 3, batch norm, leaky
ReLU; max-pool and dropout 0.25 after the first two), global average pool, then with the
context a 32-unit layer and one logit (about 50,000 weights).

Training (:func:`fit_leg_cnn`): every epoch takes all leg cut-outs and four times as many
negatives drawn afresh (class balance), Adam with a one-cycle learning rate, logistic loss;
augmentation: mirroring (half the samples flipped across the bearing) and, for half the
samples, *background clearing*: every bin more than 0.3 ``DEPTH_M`` from the centre's range
reads as no return. The labelled recordings are "extracted" bags whose surroundings of the
person were cleared to no-returns by different amounts (positive_6 and 7 keep 55 % of the
beams valid, positive_1-3 84 %), so without it the network learns the training rooms'
background instead of the leg (measured: 0.540 max F1 without, 0.695 with, on issue 11's
test files). Weights are saved as a plain ``.npz`` (no pickle) with the training command,
split and seed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from skills.perception.laser.laser_boost import ModelError

POINTS = 48
"""Bins per cut-out."""
SUBSAMPLES = 4
"""Nearest-beam samples averaged per bin."""
WIDTH_M = 1.66
"""Width of a cut-out at the segment's range [m]."""
DEPTH_M = 1.0
"""Range differences are clipped to +- this [m]."""
CHANNELS = 2
CLEAR_BAND = 0.3
"""Background clearing keeps bins within this share of ``DEPTH_M`` of the centre's range."""
NEGATIVES_PER_LEG = 4
BATCH = 128


def cutouts(ranges_m: np.ndarray, angles_rad: np.ndarray, valid: np.ndarray,
            centres_m: np.ndarray) -> np.ndarray:  # fmt: skip
    """Cut-outs ``(s, CHANNELS, POINTS)`` around segment centroids ``(s, 2)`` (module
    docstring): channel 0 the clipped, scaled range difference, channel 1 the invalid share."""
    c = np.asarray(centres_m, dtype=np.float64).reshape(-1, 2)
    r_all = np.asarray(ranges_m, dtype=np.float64)
    a_all = np.asarray(angles_rad, dtype=np.float64)
    n = r_all.shape[0]
    if c.shape[0] == 0 or n < 2:
        out = np.zeros((c.shape[0], CHANNELS, POINTS), dtype=np.float32)
        out[:] = 1.0
        return out
    rc = np.maximum(np.hypot(c[:, 0], c[:, 1]), 0.05)
    phi = np.arctan2(c[:, 1], c[:, 0])
    half = np.arctan(0.5 * WIDTH_M / rc)
    k = POINTS * SUBSAMPLES
    u = (np.arange(k) + 0.5) / k * 2.0 - 1.0
    bearings = phi[:, None] + half[:, None] * u[None, :]
    inc = (a_all[-1] - a_all[0]) / (n - 1)
    idx = np.rint((bearings - a_all[0]) / inc).astype(np.int64)
    inside = (idx >= 0) & (idx < n)
    idx = np.clip(idx, 0, n - 1)
    ok = np.asarray(valid, dtype=bool)[idx] & inside
    d = np.clip(np.where(ok, r_all[idx] - rc[:, None], DEPTH_M), -DEPTH_M, DEPTH_M) / DEPTH_M
    shape = (c.shape[0], POINTS, SUBSAMPLES)
    return np.stack([d.reshape(shape).mean(axis=2), (~ok).reshape(shape).mean(axis=2)],
                    axis=1).astype(np.float32)  # fmt: skip


def _net(n_context: int) -> Any:
    import torch
    from torch import nn

    def block(c_in: int, c_out: int) -> list[nn.Module]:
        return [nn.Conv1d(c_in, c_out, 3, padding=1), nn.BatchNorm1d(c_out), nn.LeakyReLU(0.1)]

    class LegNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.conv = nn.Sequential(
                *block(CHANNELS, 32), *block(32, 32), nn.MaxPool1d(2), nn.Dropout(0.25),
                *block(32, 64), *block(64, 64), nn.MaxPool1d(2), nn.Dropout(0.25),
                *block(64, 64), *block(64, 64),
            )  # fmt: skip
            self.head = nn.Sequential(nn.Linear(64 + n_context, 32), nn.LeakyReLU(0.1),
                                      nn.Linear(32, 1))  # fmt: skip

        def forward(self, cut: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
            h = self.conv(cut).mean(dim=2)
            return self.head(torch.cat([h, ctx], dim=1))[:, 0]

    return LegNet()


class LegCnn:
    """The trained network, its context standardisation, threshold and metadata."""

    def __init__(self, net: Any, mean: np.ndarray, std: np.ndarray, threshold: float,
                 meta: dict[str, Any]) -> None:  # fmt: skip
        self.net, self.mean, self.std = net, mean, std
        self.threshold_score = float(threshold)
        self.meta = meta

    def score(self, cut: np.ndarray, context: np.ndarray) -> np.ndarray:
        """Leg probability of each segment ``(s,)`` from its cut-out and context features."""
        import torch

        if cut.shape[0] == 0:
            return np.zeros(0)
        ctx = ((np.asarray(context) - self.mean) / self.std).astype(np.float32)
        out = []
        with torch.no_grad():
            for b in range(0, cut.shape[0], 4096):
                x = torch.from_numpy(np.ascontiguousarray(cut[b : b + 4096], dtype=np.float32))
                out.append(torch.sigmoid(self.net(x, torch.from_numpy(ctx[b : b + 4096]))))
        return torch.cat(out).numpy().astype(np.float64)

    def save(self, path: Path) -> None:
        state = {k: v.detach().numpy() for k, v in self.net.state_dict().items()}
        meta = {**self.meta, "threshold_score": self.threshold_score,
                "n_context": int(self.mean.shape[0])}  # fmt: skip
        with open(path, "wb") as fh:
            np.savez_compressed(fh, mean=self.mean, std=self.std,
                                meta=np.array(json.dumps(meta, sort_keys=True)),
                                **{f"w:{k}": v for k, v in state.items()})  # fmt: skip

    @staticmethod
    def load(path: Path) -> LegCnn:
        import torch

        p = Path(path)
        try:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                net = _net(int(meta["n_context"]))
                state = {k[2:]: torch.from_numpy(z[k].copy()) for k in z.files
                         if k.startswith("w:")}  # fmt: skip
                net.load_state_dict(state)
                net.eval()
                return LegCnn(net, z["mean"], z["std"], float(meta["threshold_score"]), meta)
        except FileNotFoundError as e:
            raise ModelError(f"{p}: no such model file") from e
        except Exception as e:
            raise ModelError(f"{p}: not a leg CNN model ({type(e).__name__}: {e})") from e


def fit_leg_cnn(cut: np.ndarray, context: np.ndarray, y: np.ndarray, *, epochs: int,
                seed: int) -> LegCnn:  # fmt: skip
    """Train on cut-outs ``(N, CHANNELS, POINTS)``, context ``(N, C)`` and labels ``(N,)``
    in {0, 1} (module docstring: balanced epochs, mirroring, background clearing)."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # bit-identical runs, and no thread contention on a busy machine
    try:
        return _fit(cut, context, y, epochs=epochs, seed=seed)
    finally:
        torch.set_num_threads(threads)


def _fit(cut: np.ndarray, context: np.ndarray, y: np.ndarray, *, epochs: int,
         seed: int) -> LegCnn:  # fmt: skip
    import torch

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    mean = context.mean(axis=0)
    std = np.maximum(context.std(axis=0), 1e-6)
    net = _net(context.shape[1])
    x1 = torch.from_numpy(np.ascontiguousarray(cut, dtype=np.float32))
    x2 = torch.from_numpy(((context - mean) / std).astype(np.float32))
    lab = np.asarray(y, dtype=bool)
    t = torch.from_numpy(lab.astype(np.float32))
    pos, neg = np.flatnonzero(lab), np.flatnonzero(~lab)
    n_neg = min(neg.shape[0], NEGATIVES_PER_LEG * max(pos.shape[0], 1))
    steps = -(-(pos.shape[0] + n_neg) // BATCH)
    opt = torch.optim.Adam(net.parameters(), lr=2e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=2e-3, total_steps=epochs * steps)
    loss_fn = torch.nn.BCEWithLogitsLoss()
    for _ in range(epochs):
        net.train()
        order = rng.permutation(np.concatenate([pos, rng.choice(neg, n_neg, replace=False)]))
        for b in range(0, order.shape[0], BATCH):
            i = torch.from_numpy(order[b : b + BATCH])
            xb = x1[i].clone()
            flip = torch.from_numpy(rng.random(i.shape[0]) < 0.5)
            xb[flip] = xb[flip].flip(2)
            clear = torch.from_numpy(rng.random(i.shape[0]) < 0.5)[:, None] & (
                xb[:, 0].abs() > CLEAR_BAND
            )
            xb[:, 0] = torch.where(clear, torch.ones_like(xb[:, 0]), xb[:, 0])
            xb[:, 1] = torch.where(clear, torch.ones_like(xb[:, 1]), xb[:, 1])
            opt.zero_grad()
            loss = loss_fn(net(xb, x2[i]), t[i])
            loss.backward()
            opt.step()
            sched.step()
    net.eval()
    return LegCnn(net, mean, std, 0.5, {"epochs": epochs, "seed": seed})
