// The explicit instantiations of the smooth-normal templates (normals.h), compiled once here
// instead of in every translation unit that tessellates.
#include "glint/reference/normals.h"

namespace glint {

template std::vector<Vec3<float>> smoothNormals(std::span<const Vec3<float>>,
                                                std::span<const std::uint32_t>, VertexWeighting);
template std::vector<Vec3<double>> smoothNormals(std::span<const Vec3<double>>,
                                                 std::span<const std::uint32_t>, VertexWeighting);
template std::vector<Vec3<long double>> smoothNormals(std::span<const Vec3<long double>>,
                                                      std::span<const std::uint32_t>,
                                                      VertexWeighting);
template std::vector<Vec3<double>> linkNewellNormals(std::span<const Vec3<double>>,
                                                     std::span<const std::uint32_t>);

}  // namespace glint
