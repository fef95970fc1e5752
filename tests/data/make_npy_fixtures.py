#!/usr/bin/python3
"""Writes the numpy-made fixtures that tests/test_npy.cpp reads (run by a developer,
with Debian's python3-numpy; the outputs are committed)."""
import numpy as np

a = {
    "f32": np.arange(12, dtype=np.float32).reshape(3, 4) / 4,
    "f64_fortran": np.asfortranarray(np.arange(24, dtype=np.float64).reshape(2, 3, 4)),
    "i32": np.array([-3, 0, 7], dtype=np.int32),
    "i64": np.array([[1 << 40, -5]], dtype=np.int64),
    "u8": np.array([0, 128, 255], dtype=np.uint8),
    "b": np.array([True, False, True]),
    "gender": np.array("female"),
    "mocap_framerate": np.array(120.0),
    "names": np.array(["pelvis", "jaw", "é"]),
    "raw": np.array([b"ab", b"c"]),
    "big_endian": np.array([1.5, -2.25], dtype=">f8"),
    "obj": np.array([{"a": 1}], dtype=object),
}
np.savez_compressed("numpy_compressed.npz", **a)
np.savez("numpy_stored.npz", **{k: v for k, v in a.items() if k != "obj"})
np.save("numpy_fortran.npy", a["f64_fortran"])
