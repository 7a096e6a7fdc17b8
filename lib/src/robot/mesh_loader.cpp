#include "clearance/robot/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <sstream>

namespace clearance {

TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!(scale.allFinite() && (scale.array() > 0.0).all())) {
    std::ostringstream text;
    text << "mesh '" << path << "': scale is not finite and positive (" << scale.transpose() << ")";
    throw MeshError(text.str());
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    // assimp also refuses a file with no vertices ("No output meshes").
    throw MeshError("cannot read mesh '" + path + "', or it has no vertices (assimp: " + importer.GetErrorString() +
                    ")");
  }
  TriangleMesh out;
  for (unsigned int i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh& mesh = *scene->mMeshes[i];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector3d p_M = scale.cwiseProduct(Eigen::Vector3d(p.x, p.y, p.z));
      if (!p_M.allFinite()) throw MeshError("mesh '" + path + "' has a non-finite vertex");
      out.vertices.push_back(p_M);
    }
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) out.triangles.push_back(offset + static_cast<int>(face.mIndices[k]));
    }
  }
  if (out.vertices.empty()) throw MeshError("mesh '" + path + "' has no vertices");
  return out;
}

}  // namespace clearance
