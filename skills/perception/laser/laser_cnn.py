"""A small 1-D convolutional leg detector on distance-normalised scan cut-outs (in the spirit
of DROW, Beyer et al. 2016, and DR-SPAAM, Jia et al. 2020), trained here with torch on CPU.

Cut-out (numpy, :func:`cutouts`): around each segment's centroid (range ``r``, bearing
``phi``) the scan is resampled at :data:`POINTS` bearings spanning a fixed metric width
:data:`WIDTH_M` at that range (``phi +- atan(W / 2r)``), by nearest beam; each sample is its
range minus ``r``, clipped to ``[-DEPTH_M, DEPTH_M]`` and divided by ``DEPTH_M`` (an invalid
beam reads ``+1``: nothing within the depth). The same person therefore gives the same
cut-out at any range, only sampled more coarsely when far. The network sees the cut-out plus
the segment's context features (:mod:`.laser_context`, standardised with the training
set's mean and spread, which are stored with the weights).

Network: three convolutions (16, 32, 32 channels, kernels 5, 5, 3, ReLU, one max-pool),
global max-pool, then with the context a 32-unit hidden layer and one logit. Trained with
Adam and a class-weighted logistic loss; the weights are saved as a plain ``.npz`` (no
pickle) with the training command, split and seed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from skills.perception.laser.laser_boost import ModelError

POINTS = 48
WIDTH_M = 1.0
DEPTH_M = 0.8


def cutouts(ranges_m: np.ndarray, angles_rad: np.ndarray, valid: np.ndarray,
            centres_m: np.ndarray) -> np.ndarray:  # fmt: skip
    """Cut-outs ``(s, POINTS)`` around segment centroids ``(s, 2)`` (module docstring)."""
    c = np.asarray(centres_m, dtype=np.float64).reshape(-1, 2)
    r_all = np.asarray(ranges_m, dtype=np.float64)
    a_all = np.asarray(angles_rad, dtype=np.float64)
    if c.shape[0] == 0 or r_all.shape[0] < 2:
        return np.zeros((c.shape[0], POINTS), dtype=np.float32)
    rc = np.maximum(np.hypot(c[:, 0], c[:, 1]), 0.05)
    phi = np.arctan2(c[:, 1], c[:, 0])
    half = np.arctan(0.5 * WIDTH_M / rc)
    u = (np.arange(POINTS) + 0.5) / POINTS * 2.0 - 1.0
    bearings = phi[:, None] + half[:, None] * u[None, :]
    inc = (a_all[-1] - a_all[0]) / (a_all.shape[0] - 1)
    idx = np.rint((bearings - a_all[0]) / inc).astype(np.int64)
    inside = (idx >= 0) & (idx < r_all.shape[0])
    idx = np.clip(idx, 0, r_all.shape[0] - 1)
    ok = np.asarray(valid, dtype=bool)[idx] & inside
    d = np.where(ok, r_all[idx] - rc[:, None], DEPTH_M)
    return (np.clip(d, -DEPTH_M, DEPTH_M) / DEPTH_M).astype(np.float32)


def _net(n_context: int) -> Any:
    import torch
    from torch import nn

    class LegNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.conv = nn.Sequential(
                nn.Conv1d(1, 16, 5, padding=2), nn.ReLU(), nn.MaxPool1d(2),
                nn.Conv1d(16, 32, 5, padding=2), nn.ReLU(),
                nn.Conv1d(32, 32, 3, padding=1), nn.ReLU(),
            )  # fmt: skip
            self.head = nn.Sequential(nn.Linear(32 + n_context, 32), nn.ReLU(), nn.Linear(32, 1))

        def forward(self, cut: torch.Tensor, ctx: torch.Tensor) -> torch.Tensor:
            h = self.conv(cut[:, None, :]).amax(dim=2)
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
        with torch.no_grad():
            logit = self.net(torch.from_numpy(np.ascontiguousarray(cut, dtype=np.float32)),
                             torch.from_numpy(ctx))  # fmt: skip
        return torch.sigmoid(logit).numpy().astype(np.float64)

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
    """Train on cut-outs ``(N, POINTS)``, context ``(N, C)`` and labels ``(N,)`` in {0, 1}."""
    import torch

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    mean = context.mean(axis=0)
    std = np.maximum(context.std(axis=0), 1e-6)
    net = _net(context.shape[1])
    x1 = torch.from_numpy(np.ascontiguousarray(cut, dtype=np.float32))
    x2 = torch.from_numpy(((context - mean) / std).astype(np.float32))
    t = torch.from_numpy(np.asarray(y, dtype=np.float32))
    pos = float(t.sum())
    loss_fn = torch.nn.BCEWithLogitsLoss(
        pos_weight=torch.tensor(max((t.shape[0] - pos) / max(pos, 1.0), 1.0) ** 0.5)
    )
    opt = torch.optim.Adam(net.parameters(), lr=2e-3, weight_decay=1e-4)
    n = t.shape[0]
    for _ in range(epochs):
        order = torch.from_numpy(rng.permutation(n))
        for b in range(0, n, 256):
            i = order[b : b + 256]
            opt.zero_grad()
            loss = loss_fn(net(x1[i], x2[i]), t[i])
            loss.backward()
            opt.step()
    net.eval()
    return LegCnn(net, mean, std, 0.5, {"epochs": epochs, "seed": seed})
