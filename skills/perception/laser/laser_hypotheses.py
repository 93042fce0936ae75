"""Person hypotheses from classified GDIF origins, fused by covariance intersection
(Weinrich et al. 2014, Sec. III-D; Julier & Uhlmann 1997).

Every origin classified as a person class gives a hypothesis at its baseline centre ``C``
with a covariance: :data:`ALONG_STD_M` along the baseline (where on the 1 m baseline the
person stands is unknown) and :data:`DEPTH_STD_M` along the line of sight. Adjacent
extraction areas overlap, so one person is usually found from several origins: hypotheses
are taken in descending score and each joins the first fused hypothesis whose squared
Mahalanobis distance (under the sum of both covariances) is below :data:`GATE_CHI2`, by
covariance intersection (the weight minimising the fused covariance's trace, over a grid);
the fused label is the majority of the joined labels (ties: the higher summed score).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ALONG_STD_M = 0.25
DEPTH_STD_M = 0.1
GATE_CHI2 = 5.99
"""Squared Mahalanobis distance below which two hypotheses are one person (chi2, 2 dof, 0.95)."""
_OMEGAS = np.linspace(0.05, 0.95, 19)


@dataclass(frozen=True, slots=True)
class Hypotheses:
    """Fused hypotheses of one scan: ``xy_m`` ``(h, 2)``, ``cov`` ``(h, 2, 2)``, ``label``
    ``(h,)`` (class indices), ``score`` ``(h,)`` (the best joined score), ``members`` ``(h,)``."""

    xy_m: np.ndarray
    cov: np.ndarray
    label: np.ndarray
    score: np.ndarray
    members: np.ndarray


def baseline_covariances(centres_m: np.ndarray) -> np.ndarray:
    """Covariance ``(k, 2, 2)`` of hypotheses at baseline centres ``(k, 2)`` [m] (scanner at
    the origin): :data:`DEPTH_STD_M` along the line of sight, :data:`ALONG_STD_M` across."""
    c = np.asarray(centres_m, dtype=np.float64).reshape(-1, 2)
    r = np.maximum(np.hypot(c[:, 0], c[:, 1]), 1e-9)
    u = c / r[:, None]  # line of sight
    v = np.column_stack([-u[:, 1], u[:, 0]])
    return (DEPTH_STD_M**2 * u[:, :, None] * u[:, None, :]
            + ALONG_STD_M**2 * v[:, :, None] * v[:, None, :])  # fmt: skip


def covariance_intersection(a: np.ndarray, pa: np.ndarray, b: np.ndarray, pb: np.ndarray
                            ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Fuse ``(a, pa)`` and ``(b, pb)`` (2-D mean, covariance) without knowing their
    correlation: ``P^-1 = w pa^-1 + (1 - w) pb^-1`` with ``w`` minimising ``trace(P)``."""
    ia, ib = np.linalg.inv(pa), np.linalg.inv(pb)
    infos = _OMEGAS[:, None, None] * ia + (1.0 - _OMEGAS)[:, None, None] * ib
    covs = np.linalg.inv(infos)
    k = int(np.argmin(np.trace(covs, axis1=1, axis2=2)))
    w, p = float(_OMEGAS[k]), covs[k]
    return p @ (w * ia @ a + (1.0 - w) * ib @ b), p


def fuse(xy_m: np.ndarray, cov: np.ndarray, label: np.ndarray, score: np.ndarray,
         n_classes: int, gate_chi2: float = GATE_CHI2) -> Hypotheses:  # fmt: skip
    """Fuse one scan's hypotheses (see the module docstring)."""
    xy = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    sc = np.asarray(score, dtype=np.float64).reshape(-1)
    lab = np.asarray(label, dtype=np.int64).reshape(-1)
    means: list[np.ndarray] = []
    covs: list[np.ndarray] = []
    votes: list[np.ndarray] = []
    best: list[float] = []
    count: list[int] = []
    for i in np.argsort(-sc, kind="stable"):
        joined = False
        for f in range(len(means)):
            nu = xy[i] - means[f]
            if float(nu @ np.linalg.solve(cov[i] + covs[f], nu)) < gate_chi2:
                means[f], covs[f] = covariance_intersection(means[f], covs[f], xy[i], cov[i])
                votes[f][lab[i]] += 1.0 + 1e-6 * sc[i]
                count[f] += 1
                joined = True
                break
        if not joined:
            v = np.zeros(n_classes)
            v[lab[i]] = 1.0 + 1e-6 * sc[i]
            means.append(xy[i].copy())
            covs.append(np.array(cov[i], dtype=np.float64))
            votes.append(v)
            best.append(float(sc[i]))
            count.append(1)
    h = len(means)
    return Hypotheses(
        np.array(means).reshape(h, 2), np.array(covs).reshape(h, 2, 2),
        np.array([int(np.argmax(v)) for v in votes], dtype=np.int64),
        np.array(best), np.array(count, dtype=np.int64),
    )  # fmt: skip
