"""Curvature classification of tactile patterns (paper 001, section 5).

A fully connected network of 256, 8, 5 and 10 units trained by back-propagation: scikit-learn's
:class:`~sklearn.neural_network.MLPClassifier` with hidden layers (8, 5).  The inputs are scaled by
one global factor (the inverse standard deviation of all training values), not site by site:
standardising each site would blow the noise of the silent peripheral sites up to the size of the
contact's signal (measured: 70-85 % held-out accuracy per site against 95-98 % globally, 0.5 %
noise).  Ten classes split 10-30 mm evenly (2 mm per class).

:func:`class_prototypes` chooses the reference database of the tactile servo (paper section 5:
"for each curvature class, one of the training patterns of the classifying network was chosen as a
prototypical pattern"): the training pattern of each class nearest to the class mean.
"""

from __future__ import annotations

import copy
import math
import warnings
from typing import Annotated

import numpy as np
from pydantic import Field
from sklearn.exceptions import ConvergenceWarning
from sklearn.neural_network import MLPClassifier

from bodyschema.config import Config, param
from bodyschema.errors import InputError
from bodyschema.perception.tactile_features import pattern_distance

__all__ = [
    "CurvatureClassifier",
    "CurvatureClassifierConfig",
    "radius_class",
    "class_edges",
    "class_prototypes",
]


class CurvatureClassifierConfig(Config):
    """The 256-8-5-10 back-propagation network and how it is trained."""

    hidden: tuple[Annotated[int, Field(ge=1, le=1024)], ...] = param(
        (8, 5),
        paper=[8, 5],
        min_length=1,
        max_length=4,
        doc="hidden layer sizes (paper: 8 and 5 units); 1-4 layers of 1-1024 units (a 256-input network "
        "on a few hundred patterns needs no more)",
    )
    l2: float = param(
        3.0,
        ge=0,
        le=1000.0,
        doc="L2 penalty (scikit-learn alpha), chosen by 5-fold cross-validation on training patterns "
        "of the cutaneo-motor run (0.3: 0.85-0.97, one fold stuck; 1: 0.96-0.97; 3: 0.96-0.98); at "
        "most 1000, where every weight is held at zero",
    )
    restarts: int = param(
        5,
        ge=1,
        le=50,
        doc="initial weights tried until the network learns: with a strong L2 penalty L-BFGS on the "
        "8-5 bottleneck can stop at zero weights (chance loss); one try would keep such a network; "
        "at most 50 (each try is a full L-BFGS fit)",
    )
    max_iter: int = param(
        5000, ge=1, le=100000, doc="L-BFGS iterations (at most 100 000: minutes per fit on 2 cores)"
    )


def class_edges(r_min: float, r_max: float, n_classes: int) -> np.ndarray:
    """Class boundaries, shape (n_classes + 1,), m (the paper: 10 classes over 10-30 mm)."""
    return np.linspace(r_min, r_max, n_classes + 1)


def class_prototypes(patterns: np.ndarray, labels: np.ndarray, n_classes: int) -> np.ndarray:
    """One prototypical pattern per class: the member nearest (Euclidean) to its class mean.

    Args:
        patterns: Training patterns, shape (B, 16, 16).
        labels: Their classes 0..n_classes-1, shape (B,).
        n_classes: Number of classes.

    Returns:
        Shape (n_classes, 16, 16), row k a member of class k.

    Raises:
        InputError: If a class has no pattern.
    """
    pats = np.asarray(patterns, dtype=float)
    lab = np.asarray(labels)
    out = []
    for k in range(n_classes):
        members = pats[lab == k]
        if len(members) == 0:
            raise InputError(f"class {k} has no training pattern to choose a prototype from")
        mean = members.mean(axis=0)
        out.append(members[int(np.argmin([pattern_distance(m, mean) for m in members]))])
    return np.array(out)


def radius_class(radius: float | np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Class index of each radius (m).

    Raises:
        InputError: For a radius outside the classes' range.
    """
    r = np.asarray(radius, dtype=float)
    if np.any((r < edges[0]) | (r > edges[-1])):
        raise InputError(f"radius outside the classified range {edges[0] * 1e3:.1f}-{edges[-1] * 1e3:.1f} mm")
    return np.clip(np.searchsorted(edges, r, side="right") - 1, 0, len(edges) - 2)


class CurvatureClassifier:
    """A 256-8-5-10 back-propagation network on tactile patterns.

    Args:
        config: Layers and training (:class:`CurvatureClassifierConfig`).  Initial weights are tried
            in turn (``config.restarts``) until a network learns: with a strong L2 penalty, L-BFGS
            on the 8-5 bottleneck sometimes stops within a few iterations at the all-zero point,
            whose training loss is chance (ln of the number of classes).  A network whose loss is
            not 10 % below chance is discarded; if none learns, the lowest loss is kept.
        seed: Seed of the first network's initial weights (the k-th try uses ``seed + k``).
    """

    def __init__(self, config: CurvatureClassifierConfig | None = None, seed: int = 0) -> None:
        self.config = config or CurvatureClassifierConfig()
        self.hidden = tuple(self.config.hidden)
        self.seed = int(seed)
        self.restarts = int(self.config.restarts)
        self.net = self._make(self.seed, self.config.l2, self.config.max_iter)
        self.scale = 1.0
        self.fitted = False
        self.attempts = 0

    def _make(self, seed: int, l2: float, max_iter: int) -> MLPClassifier:
        return MLPClassifier(
            hidden_layer_sizes=self.hidden,
            solver="lbfgs",
            alpha=l2,
            max_iter=max_iter,
            random_state=seed,
        )

    @staticmethod
    def _x(patterns: np.ndarray) -> np.ndarray:
        x = np.asarray(patterns, dtype=float)
        if x.ndim == 3:
            x = x.reshape(len(x), -1)
        if x.ndim != 2 or not np.all(np.isfinite(x)):
            raise InputError(f"patterns must be finite, shape (B, 16, 16) or (B, 256); got {x.shape}")
        return x

    def fit(self, patterns: np.ndarray, labels: np.ndarray) -> CurvatureClassifier:
        """Train on patterns (B, 16, 16) with class labels (B,)."""
        x = self._x(patterns)
        sd = float(x.std())
        self.scale = 1.0 / sd if sd > 0 else 1.0
        y = np.asarray(labels)
        chance = math.log(max(len(np.unique(y)), 2))
        params = self.net.get_params()
        best: MLPClassifier | None = None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            for k in range(self.restarts):
                net = self._make(self.seed + k, params["alpha"], params["max_iter"])
                net.fit(x * self.scale, y)
                if best is None or net.loss_ < best.loss_:
                    best = net
                if net.loss_ < 0.9 * chance:
                    break
        assert best is not None
        self.net = best
        self.attempts = k + 1
        self.fitted = True
        return self

    def adapted(self, patterns: np.ndarray, labels: np.ndarray, max_iter: int = 300) -> CurvatureClassifier:
        """A copy trained further on new patterns, starting from this network's weights."""
        if not self.fitted:
            raise InputError("the curvature classifier is not trained; call fit() first")
        other = copy.deepcopy(self)
        other.net.set_params(warm_start=True, max_iter=max_iter)
        x = other._x(patterns)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            other.net.fit(x * other.scale, np.asarray(labels))
        return other

    def predict(self, patterns: np.ndarray) -> np.ndarray:
        """Class labels of patterns (B, 16, 16), shape (B,)."""
        if not self.fitted:
            raise InputError("the curvature classifier is not trained; call fit() first")
        return self.net.predict(self._x(patterns) * self.scale)

    def accuracy(self, patterns: np.ndarray, labels: np.ndarray) -> float:
        """Fraction of patterns classified correctly."""
        return float(np.mean(self.predict(patterns) == np.asarray(labels)))
