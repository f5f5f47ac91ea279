// A downstream program: builds a mesh, converts its unit, and prints a summary.
#include <pcl/mlwave/common/mesh.h>

#include <iostream>

int
main ()
{
  pcl::mlwave::Mesh mesh;
  mesh.unit = pcl::mlwave::LengthUnit::Centimetre;
  mesh.vertices.resize (3, 4);
  mesh.vertices << 0, 2, 2, 0,
                   0, 0, 2, 2,
                   0, 0, 0, 0;
  mesh.faces.add ({0, 1, 2});
  mesh.faces.add ({0, 2, 3});
  mesh.validate ();
  mesh.convertTo (pcl::mlwave::LengthUnit::Millimetre);
  std::cout << "consumer ok: " << mesh.numVertices () << " vertices, " << mesh.numFaces () << " faces, "
            << mesh.vertices (0, 1) << " mm\n";
  return 0;
}
