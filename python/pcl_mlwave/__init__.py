"""pcl_mlwave: the multilinear wavelet face model (Brunton, Bolkart, Wuhrer, ECCV 2014) from Python.

Load a model, synthesise faces, read and write scans and landmarks, fit the model to a scan and track
sequences, with numpy arrays in and out (points are (N, 3) float64, mm):

    import pcl_mlwave as mlw
    model = mlw.load_model()                                   # the shipped default model
    scan = mlw.load_mesh("data/sample/bs000_E_HAPPY_0.bnt.gz")
    landmarks = mlw.load_landmarks("data/sample/bs000_E_HAPPY_0.lm3")   # template names, mm
    result = mlw.fit(model, scan, landmarks=landmarks)
    mlw.save_mesh("fit.obj", result.mesh())

Errors are MlwError subclasses with the library's messages: FileError (also an OSError) for files,
InvalidInputError (also a ValueError) for arguments, NoFaceError (an InvalidInputError) for a fit without
landmarks that finds no face; wrong array dtypes raise TypeError.
"""

from ._core import (
    __version__,
    MlwError,
    FileError,
    InvalidInputError,
    NoFaceError,
    Model,
    load_model,
    Fitter,
    FitResult,
    fit,
    SequenceTracker,
    load_mesh,
    save_mesh,
    load_landmarks,
    save_landmarks,
    load_fit_weights,
    save_fit_weights,
    load_similarity,
    readable_mesh_extensions,
    writable_mesh_extensions,
    unit_factor,
    data_file,
)
from .mesh import Mesh

__all__ = [
    "MlwError", "FileError", "InvalidInputError", "NoFaceError",
    "Model", "load_model",
    "Fitter", "FitResult", "fit", "SequenceTracker",
    "Mesh", "load_mesh", "save_mesh", "load_landmarks", "save_landmarks",
    "load_fit_weights", "save_fit_weights", "load_similarity",
    "readable_mesh_extensions", "writable_mesh_extensions", "unit_factor", "data_file",
]
