"""The Mesh class: a polygon mesh or point cloud as numpy arrays (the library's pcl::mlwave::Mesh)."""

import numpy as np

__all__ = ["Mesh"]


class Mesh:
    """A polygon mesh or point cloud.

    vertices        (N, 3) float64 positions.
    faces           (F, k) int32 vertex indices when every polygon has k corners (an (0, 3) array for a
                    cloud), else a list of 1-D int32 arrays (OBJ and VRML files may mix triangles and quads).
    normals         (N, 3) unit normals, or None.
    mask            (N,) uint8, 1 where a vertex carries no data (holes, fill), or None.
    texcoords       (T, 2) texture coordinates with texcoord_faces (laid out as faces), or None.
    unit            'mm', 'cm' or 'm': the unit the coordinates are in.

    The arrays are checked where the mesh is used (save_mesh, fit): a wrong shape raises InvalidInputError,
    a wrong dtype TypeError, and face indices out of range InvalidInputError naming the face.
    """

    __slots__ = ("vertices", "faces", "normals", "mask", "texcoords", "texcoord_faces", "unit")

    def __init__(self, vertices, faces=None, normals=None, mask=None, texcoords=None, texcoord_faces=None,
                 unit="mm"):
        self.vertices = np.asarray(vertices)
        self.faces = np.zeros((0, 3), dtype=np.int32) if faces is None else (
            faces if isinstance(faces, list) else np.asarray(faces))
        self.normals = None if normals is None else np.asarray(normals)
        self.mask = None if mask is None else np.asarray(mask)
        self.texcoords = None if texcoords is None else np.asarray(texcoords)
        self.texcoord_faces = texcoord_faces
        self.unit = unit

    @property
    def num_vertices(self):
        return len(self.vertices)

    @property
    def num_faces(self):
        return len(self.faces)

    @property
    def is_cloud(self):
        """True when the mesh has no faces."""
        return self.num_faces == 0

    def converted_to(self, unit):
        """A copy with the positions rescaled into unit ('mm', 'cm', 'm'); normals are unit length and stay."""
        from ._core import unit_factor
        factor = unit_factor(self.unit, unit)
        return Mesh(self.vertices * factor, self.faces, self.normals, self.mask, self.texcoords,
                    self.texcoord_faces, unit)

    def __repr__(self):
        kind = "cloud" if self.is_cloud else f"{self.num_faces} faces"
        extras = [name for name in ("normals", "mask", "texcoords") if getattr(self, name) is not None]
        return (f"<pcl_mlwave.Mesh {self.num_vertices} vertices, {kind}"
                + (", " + ", ".join(extras) if extras else "") + f", {self.unit}>")
