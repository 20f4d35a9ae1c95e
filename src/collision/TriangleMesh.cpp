#include "cablenav/collision/TriangleMesh.h"

#include <cmath>
#include <fstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "cablenav/Errors.h"

namespace cablenav::collision
{
    TriangleMesh TriangleMesh::load(const std::string &path, double scale)
    {
        if (!(scale > 0) || !std::isfinite(scale))
            throw InputError("mesh scale: expected a positive number, got " + std::to_string(scale));
        {
            std::ifstream probe(path);
            if (!probe)
                throw InputError("cannot open the mesh file \"" + path + "\"");
        }
        Assimp::Importer importer;
        // node transforms are baked into the vertices; polygons become triangles; points and lines dropped
        importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        const aiScene *scene = importer.ReadFile(
            path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                      aiProcess_SortByPType);
        if (scene == nullptr)
            throw InputError("cannot read the mesh file \"" + path + "\" (" + importer.GetErrorString() + ")");
        TriangleMesh m;
        m.path = path;
        for (unsigned int k = 0; k < scene->mNumMeshes; ++k)
        {
            const aiMesh *mesh = scene->mMeshes[k];
            const int offset = static_cast<int>(m.vertices.size());
            for (unsigned int v = 0; v < mesh->mNumVertices; ++v)
            {
                const aiVector3D &p = mesh->mVertices[v];
                m.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
                if (!m.vertices.back().allFinite())
                    throw InputError("mesh file \"" + path + "\": a vertex is not finite");
            }
            for (unsigned int f = 0; f < mesh->mNumFaces; ++f)
            {
                const aiFace &face = mesh->mFaces[f];
                if (face.mNumIndices != 3)
                    continue;
                m.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                         offset + static_cast<int>(face.mIndices[1]),
                                         offset + static_cast<int>(face.mIndices[2]));
            }
        }
        if (m.triangles.empty())
            throw InputError("mesh file \"" + path + "\" holds no triangle");
        return m;
    }
}  // namespace cablenav::collision
