"""The environments' spaces: Gymnasium's when gymnasium is importable, else these, with the same attributes and
methods (Gymnasium is not a Debian package, and uavsim does not depend on it).

    Discrete(n, start=0)                  one of n actions: n, start, shape (), dtype int64
    Box(low, high, shape=None, dtype)     an array within [low, high]: low, high, shape, dtype
    MultiDiscrete(nvec)                   one action per entry (a VectorEnv's actions): nvec, shape, dtype
    Dict(spaces)                          a dict of spaces (the observations): spaces, [key], keys()
    batch_space(space, n)                 the space of n stacked values of SPACE (Gymnasium's
                                          gymnasium.vector.utils.batch_space)

Every space has contains(x) (and `x in space`), sample(mask=None) and seed(seed), a numpy Generator as its
np_random, as Gymnasium's: seeding is numpy's SeedSequence of the seed (gymnasium.utils.seeding.np_random),
Discrete.sample(mask=...) takes an np.int8 array of n (1: may be chosen), MultiDiscrete.sample(mask=...) a
tuple of them. `GYMNASIUM` says which ones these are.
"""

import numpy as np

try:
    import gymnasium as _gymnasium
    from gymnasium.spaces import Box, Dict, Discrete, MultiDiscrete, Space
    from gymnasium.vector.utils import batch_space
    GYMNASIUM = True
except ImportError:
    _gymnasium = None
    GYMNASIUM = False

__all__ = ["Space", "Discrete", "Box", "MultiDiscrete", "Dict", "batch_space", "GYMNASIUM"]


def np_random(seed=None):
    """gymnasium.utils.seeding.np_random's generator and seed: numpy's PCG64 over the SeedSequence of SEED
    (None: fresh entropy), and the seed it used."""
    if seed is not None and not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed = {seed!r}: a seed is a non-negative integer or None")
    sequence = np.random.SeedSequence(None if seed is None else int(seed))
    return np.random.Generator(np.random.PCG64(sequence)), sequence.entropy


def _is_integral(x):
    return isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_))


if not GYMNASIUM:
    class Space:
        """What every space has: shape, dtype, np_random (seeded by seed()), contains, sample."""

        def __init__(self, shape=None, dtype=None, seed=None):
            self._shape = None if shape is None else tuple(int(k) for k in shape)
            self.dtype = None if dtype is None else np.dtype(dtype)
            self._np_random = None
            if seed is not None:
                self.seed(seed)

        @property
        def shape(self):
            return self._shape

        @property
        def np_random(self):
            if self._np_random is None:
                self.seed()
            return self._np_random

        def seed(self, seed=None):
            """Seeds np_random; returns the seed used."""
            self._np_random, used = np_random(seed)
            return used

        def contains(self, x):
            raise NotImplementedError

        def __contains__(self, x):
            return self.contains(x)

        def sample(self, mask=None):
            raise NotImplementedError

    def _check_mask(mask, shape, where):
        if not isinstance(mask, np.ndarray) or mask.dtype != np.int8 or mask.shape != shape:
            raise AssertionError(f"{where}: a mask is an np.int8 array of shape {shape} (1: may be chosen), "
                                 f"not {type(mask).__name__} {getattr(mask, 'dtype', '')} {getattr(mask, 'shape', '')}")
        if not np.all((mask == 0) | (mask == 1)):
            raise AssertionError(f"{where}: a mask's values are 0 or 1, not {mask}")

    class Discrete(Space):
        """One of n integers, start .. start + n - 1."""

        def __init__(self, n, seed=None, start=0):
            if not _is_integral(n) or n <= 0:
                raise ValueError(f"Discrete: n = {n!r} must be a positive integer")
            self.n, self.start = np.int64(n), np.int64(start)
            super().__init__((), np.int64, seed)

        def contains(self, x):
            if _is_integral(x):
                value = int(x)
            elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
                value = int(x)
            else:
                return False
            return bool(self.start <= value < self.start + self.n)

        def sample(self, mask=None):
            """A uniform draw; with MASK (np.int8 of n), among the entries that are 1 (start if none is)."""
            if mask is None:
                return self.start + self.np_random.integers(self.n)
            _check_mask(mask, (int(self.n),), "Discrete.sample")
            allowed = np.where(mask)[0]
            if allowed.size == 0:
                return self.start
            return self.start + self.np_random.choice(allowed)

        def __repr__(self):
            return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

        def __eq__(self, other):
            return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    class Box(Space):
        """Arrays of SHAPE and DTYPE within [low, high] (scalars or arrays of the shape)."""

        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            dtype = np.dtype(dtype)
            if shape is None:
                shape = np.shape(low) if np.shape(low) else np.shape(high)
            shape = tuple(int(k) for k in shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
            if np.any(self.low > self.high):
                raise ValueError("Box: low must not exceed high")
            super().__init__(shape, dtype, seed)

        def contains(self, x):
            if not isinstance(x, np.ndarray):
                try:
                    x = np.asarray(x, dtype=self.dtype)
                except (ValueError, TypeError):
                    return False
            return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                        and np.all(x >= self.low) and np.all(x <= self.high))

        def sample(self, mask=None):
            """Uniform within the bounds (the environments' are all finite)."""
            if mask is not None:
                raise ValueError("Box.sample: a Box takes no mask")
            if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
                raise ValueError("Box.sample: this Box has infinite bounds")
            if np.issubdtype(self.dtype, np.integer):
                return self.np_random.integers(self.low, self.high, endpoint=True).astype(self.dtype)
            return self.np_random.uniform(self.low, self.high).astype(self.dtype)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                    and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    class MultiDiscrete(Space):
        """An array of integers, entry k in 0 .. nvec[k] - 1."""

        def __init__(self, nvec, dtype=np.int64, seed=None):
            self.nvec = np.array(nvec, dtype=dtype, copy=True)
            if np.any(self.nvec <= 0):
                raise ValueError("MultiDiscrete: every entry of nvec must be positive")
            self.start = np.zeros_like(self.nvec)
            super().__init__(self.nvec.shape, dtype, seed)

        def contains(self, x):
            if isinstance(x, (list, tuple)):
                x = np.array(x)
            return bool(isinstance(x, np.ndarray) and x.shape == self.shape and np.issubdtype(x.dtype, np.integer)
                        and np.all(x >= 0) and np.all(x < self.nvec))

        def sample(self, mask=None):
            """A uniform draw per entry; with MASK, a tuple of np.int8 masks, one per entry."""
            if mask is None:
                return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)
            if not isinstance(mask, tuple) or len(mask) != self.nvec.size:
                raise AssertionError(f"MultiDiscrete.sample: a mask is a tuple of {self.nvec.size} np.int8 arrays")
            out = np.zeros(self.nvec.size, dtype=self.dtype)
            for k, (n, m) in enumerate(zip(self.nvec.flat, mask)):
                _check_mask(m, (int(n),), "MultiDiscrete.sample")
                allowed = np.where(m)[0]
                out[k] = self.np_random.choice(allowed) if allowed.size else 0
            return out.reshape(self.shape)

        def __repr__(self):
            return f"MultiDiscrete({self.nvec})"

        def __eq__(self, other):
            return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)

    class Dict(Space):
        """A dict of spaces: the observations' ("nodes", "uav")."""

        def __init__(self, spaces, seed=None):
            self.spaces = dict(spaces)
            for key, space in self.spaces.items():
                if not isinstance(space, Space):
                    raise ValueError(f"Dict: {key!r} is not a space")
            super().__init__(None, None, seed)

        def seed(self, seed=None):
            """Seeds itself and each space from SEED; returns {key: seed} (and None: its own)."""
            used = super().seed(seed)
            seeds = self.np_random.integers(np.iinfo(np.int32).max, size=len(self.spaces))
            out = {None: used}
            for (key, space), s in zip(self.spaces.items(), seeds):
                out[key] = space.seed(int(s))
            return out

        def contains(self, x):
            return (isinstance(x, dict) and x.keys() == self.spaces.keys()
                    and all(space.contains(x[key]) for key, space in self.spaces.items()))

        def sample(self, mask=None):
            masks = mask or {}
            return {key: space.sample(masks.get(key)) for key, space in self.spaces.items()}

        def __getitem__(self, key):
            return self.spaces[key]

        def __iter__(self):
            return iter(self.spaces)

        def __len__(self):
            return len(self.spaces)

        def keys(self):
            return self.spaces.keys()

        def items(self):
            return self.spaces.items()

        def __repr__(self):
            return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"

        def __eq__(self, other):
            return isinstance(other, Dict) and self.spaces == other.spaces

    def batch_space(space, n=1):
        """The space of N stacked values of SPACE, as gymnasium.vector.utils.batch_space makes it."""
        if isinstance(space, Box):
            return Box(np.stack([space.low] * n), np.stack([space.high] * n), dtype=space.dtype)
        if isinstance(space, Discrete):
            return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype)
        if isinstance(space, Dict):
            return Dict({key: batch_space(s, n) for key, s in space.items()})
        raise ValueError(f"batch_space: {type(space).__name__} is not batched here")
