"""Atomic writes leave either the old complete file or the new one, never a partial file."""
from __future__ import annotations

import json

import numpy as np
import pytest

from railvib.files import atomic_path, atomic_save_npz, atomic_write_json


def test_json_and_npz_round_trip(tmp_path):
    atomic_write_json(tmp_path / "a" / "r.json", {"x": np.float64(1.5), "y": np.arange(3)})
    assert json.loads((tmp_path / "a" / "r.json").read_text()) == {"x": 1.5, "y": [0, 1, 2]}
    atomic_save_npz(tmp_path / "f.npz", t=np.linspace(0, 1, 5))
    assert np.allclose(np.load(tmp_path / "f.npz")["t"], np.linspace(0, 1, 5))


def test_failure_keeps_old_file_and_leaves_no_temp(tmp_path):
    p = tmp_path / "r.json"
    atomic_write_json(p, {"v": 1})
    with pytest.raises(RuntimeError):
        with atomic_path(p) as tmp:
            tmp.write_text('{"v": 2, "trunc')
            raise RuntimeError("killed half-way")
    assert json.loads(p.read_text()) == {"v": 1}
    assert [q.name for q in tmp_path.iterdir()] == ["r.json"]
