"""PatchSeg: body-part segmentation of 3D human meshes.

    import patchseg, trimesh
    mesh = trimesh.load("scan.obj")
    result = patchseg.segment(mesh.vertices, mesh.faces)   # or patchseg.segment("scan.obj")
    result.face_labels              # #F int32, 1 head .. 8 foot (patchseg.part_names)
    result.write("scan.ply")        # what `patchseg segment scan.obj -o scan.ply` writes

Meshes are a file path or vertices (n x 3, any float dtype) and faces (m x 3,
any integer dtype). Results are read-only NumPy arrays over the C++ buffers.
Errors are patchseg.Error: UsageError (also a ValueError) for an argument
that cannot be used, InputError (its .path) for a file or mesh that cannot
be read or processed, DeviceError for the OpenCL device; messages are the
command line's. Warnings (repaired meshes, debris) are UserWarnings.
"""

from pathlib import Path as _Path

from ._patchseg import (
    DeviceError,
    Error,
    InputError,
    Segmentation,
    Segmenter,
    TrainingProgress,
    TrainingResult,
    UsageError,
    _set_bundled_data,
    default_model,
    feature_channels,
    features,
    geodesic,
    part_name,
    part_names,
    read_mesh,
    segment,
    train,
    write_mesh,
)

# The bundled model ships inside the package: share/models/default.psm.
_set_bundled_data(_Path(__file__).resolve().parent / "share")

__all__ = [
    "DeviceError",
    "Error",
    "InputError",
    "Segmentation",
    "Segmenter",
    "TrainingProgress",
    "TrainingResult",
    "UsageError",
    "default_model",
    "feature_channels",
    "features",
    "geodesic",
    "part_name",
    "part_names",
    "read_mesh",
    "segment",
    "train",
    "write_mesh",
]
