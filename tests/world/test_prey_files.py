"""Prey weight files: anything but a finite (5, 8) + (2, 5) .npz is refused with one line."""

import numpy as np
import pytest

from cone_mj.control.prey import load_prey_weights


def bad_prey_files(folder):
    """name -> path of every kind of bad prey file."""
    good = np.random.default_rng(0).normal(size=(5, 8)), np.random.default_rng(1).normal(size=(2, 5))
    files = {}
    nan = good[0].copy()
    nan[2, 3] = np.nan
    np.savez(files.setdefault("nan", folder / "nan.npz"), w_hidden=nan, w_out=good[1])
    np.savez(files.setdefault("inf", folder / "inf.npz"), w_hidden=good[0], w_out=np.full((2, 5), np.inf))
    np.savez(whole := folder / "whole.npz", w_hidden=good[0], w_out=good[1])
    (files.setdefault("truncated", folder / "truncated.npz")).write_bytes(whole.read_bytes()[:300])
    (files.setdefault("text", folder / "text.npz")).write_text("w_hidden = [[0.1, 0.2]]\n")
    (files.setdefault("empty", folder / "empty.npz")).write_bytes(b"")
    np.savez(
        files.setdefault("strings", folder / "strings.npz"), w_hidden=np.full((5, 8), "a"), w_out=good[1]
    )
    return files


EXPECT = {
    "nan": r"w_hidden holds 1 non-finite weights \(NaN or inf\)",
    "inf": r"w_out holds 10 non-finite",
    "truncated": r"is damaged or truncated \(BadZipFile",
    "text": r"is not an \.npz .*not a zip archive",
    "empty": r"\(an empty file\)",
    "strings": r"could not convert|not allowed",
}


@pytest.mark.parametrize("kind", list(EXPECT))
def test_bad_prey_file_is_refused_with_one_line(tmp_path, kind):
    path = bad_prey_files(tmp_path)[kind]
    with pytest.raises(ValueError, match=EXPECT[kind]) as e:
        load_prey_weights(path)
    assert "\n" not in str(e.value) and str(path) in str(e.value)
