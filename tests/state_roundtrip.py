"""Test helper: a method's state_dict() through .npz (allow_pickle=False) + JSON, as a checkpoint stores
it."""

import io
import json

import numpy as np


def save_load(state: dict) -> dict:
    """Round trip through .npz (allow_pickle=False) + JSON, as a checkpoint would."""
    arrays = {k: v for k, v in state.items() if isinstance(v, np.ndarray)}
    scalars = json.loads(json.dumps({k: v for k, v in state.items() if k not in arrays}))
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    buf.seek(0)
    with np.load(buf, allow_pickle=False) as z:
        return {**scalars, **{k: z[k] for k in z.files}}
