// glTF 2.0 reading and writing through TinyGLTF.
#include "io/gltf_io.hpp"

#include "atomic_file.hpp"

#include "error.hpp"

#include <tiny_gltf.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>

namespace iseam::io {

namespace {

bool ends_with(std::string s, const char* suffix) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// Mesh files carry no images iseam needs: skip decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

// The elements of an accessor as doubles, `components` per element: floats,
// or unsigned integers (normalised to [0, 1] when the accessor says so).
std::vector<double> accessor_values(const tinygltf::Model& model, int index, int components, const std::string& where) {
    ISEAM_CHECK(index >= 0 && size_t(index) < model.accessors.size(), ISEAM_STATUS_INVALID_MESH,
                "%s: accessor %d does not exist", where.c_str(), index);
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    ISEAM_CHECK(tinygltf::GetNumComponentsInType(uint32_t(a.type)) == components, ISEAM_STATUS_INVALID_MESH,
                "%s: accessor %d has %d components per element, expected %d", where.c_str(), index,
                tinygltf::GetNumComponentsInType(uint32_t(a.type)), components);
    const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    ISEAM_CHECK(size > 0, ISEAM_STATUS_INVALID_MESH, "%s: accessor %d has an unknown component type %d", where.c_str(),
                index, a.componentType);
    std::vector<double> out(a.count * size_t(components), 0.0);
    if (a.bufferView < 0) return out;  // all zeros (glTF: no buffer view, no sparse data read)
    ISEAM_CHECK(size_t(a.bufferView) < model.bufferViews.size(), ISEAM_STATUS_INVALID_MESH,
                "%s: accessor %d names buffer view %d, which does not exist", where.c_str(), index, a.bufferView);
    const tinygltf::BufferView& v = model.bufferViews[size_t(a.bufferView)];
    ISEAM_CHECK(v.buffer >= 0 && size_t(v.buffer) < model.buffers.size(), ISEAM_STATUS_INVALID_MESH,
                "%s: buffer view %d names buffer %d, which does not exist", where.c_str(), a.bufferView, v.buffer);
    const std::vector<unsigned char>& data = model.buffers[size_t(v.buffer)].data;
    const size_t element = size_t(size) * size_t(components);
    const size_t stride = v.byteStride ? v.byteStride : element;
    const size_t first = v.byteOffset + a.byteOffset;
    ISEAM_CHECK(a.count == 0 || (v.byteOffset + v.byteLength <= data.size() &&
                                 first + stride * (a.count - 1) + element <= v.byteOffset + v.byteLength),
                ISEAM_STATUS_INVALID_MESH, "%s: accessor %d reads past the end of its buffer", where.c_str(), index);
    for (size_t e = 0; e < a.count; ++e)
        for (int c = 0; c < components; ++c) {
            const unsigned char* p = data.data() + first + e * stride + size_t(c) * size_t(size);
            double value = 0;
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: {
                    float f;
                    std::memcpy(&f, p, 4);
                    value = f;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = p[0] / (a.normalized ? 255.0 : 1.0); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    value = u / (a.normalized ? 65535.0 : 1.0);
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                    uint32_t u;
                    std::memcpy(&u, p, 4);
                    value = u;
                    break;
                }
                default:
                    fail(ISEAM_STATUS_INVALID_MESH, format("%s: accessor %d has component type %d, which iseam does "
                                                           "not read here",
                                                           where.c_str(), index, a.componentType));
            }
            out[e * size_t(components) + size_t(c)] = value;
        }
    return out;
}

}  // namespace

Mesh read_gltf(const string& path_in) {
    const std::string path(path_in.c_str());  // tinygltf speaks std::string
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    struct stat st;
    ISEAM_CHECK(::stat(path.c_str(), &st) == 0, ISEAM_STATUS_IO_ERROR, "%s: cannot open: %s", path.c_str(),
                std::strerror(errno));
    const bool ok = ends_with(path, ".glb") ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                            : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    ISEAM_CHECK(ok, ISEAM_STATUS_INVALID_MESH, "%s: not a valid glTF file: %s", path.c_str(),
                err.empty() ? "(no detail)" : err.c_str());
    Mesh m;
    std::map<std::tuple<float, float, float>, uint32_t> weld;  // exact positions -> vertex
    std::vector<double> uvs;
    bool any_uv = false, any_without_uv = false;
    for (size_t mi = 0; mi < model.meshes.size(); ++mi)
        for (size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
            const tinygltf::Primitive& prim = model.meshes[mi].primitives[pi];
            const std::string where = format("%s: mesh %zu primitive %zu", path.c_str(), mi, pi).c_str();
            ISEAM_CHECK(prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode == -1, ISEAM_STATUS_INVALID_MESH,
                        "%s: mode %d; only triangles (mode 4) are read", where.c_str(), prim.mode);
            const auto pos = prim.attributes.find("POSITION");
            ISEAM_CHECK(pos != prim.attributes.end(), ISEAM_STATUS_INVALID_MESH, "%s: no POSITION", where.c_str());
            const std::vector<double> p = accessor_values(model, pos->second, 3, where + " POSITION");
            const size_t nv = p.size() / 3;
            const auto tex = prim.attributes.find("TEXCOORD_0");
            std::vector<double> t;
            if (tex != prim.attributes.end()) {
                t = accessor_values(model, tex->second, 2, where + " TEXCOORD_0");
                ISEAM_CHECK(t.size() / 2 == nv, ISEAM_STATUS_INVALID_MESH, "%s: %zu UVs for %zu positions",
                            where.c_str(), t.size() / 2, nv);
                any_uv = true;
            } else {
                any_without_uv = true;
            }
            std::vector<double> idx;
            if (prim.indices >= 0) idx = accessor_values(model, prim.indices, 1, where + " indices");
            else
                for (size_t k = 0; k < nv; ++k) idx.push_back(double(k));
            ISEAM_CHECK(idx.size() % 3 == 0, ISEAM_STATUS_INVALID_MESH, "%s: %zu indices, not a multiple of 3",
                        where.c_str(), idx.size());
            std::vector<uint32_t> vertex(nv);
            for (size_t k = 0; k < nv; ++k) {
                const std::tuple<float, float, float> key{float(p[3 * k]), float(p[3 * k + 1]), float(p[3 * k + 2])};
                const auto it = weld.find(key);
                if (it != weld.end()) {
                    vertex[k] = it->second;
                } else {
                    vertex[k] = uint32_t(m.positions.size() / 3);
                    weld.emplace(key, vertex[k]);
                    m.positions.insert(m.positions.end(), {p[3 * k], p[3 * k + 1], p[3 * k + 2]});
                }
            }
            for (size_t k = 0; k < idx.size(); ++k) {
                const size_t i = size_t(idx[k]);
                ISEAM_CHECK(i < nv, ISEAM_STATUS_INVALID_MESH, "%s: index %zu is past the %zu vertices", where.c_str(),
                            i, nv);
                m.corners.push_back(vertex[i]);
                if (!t.empty()) uvs.insert(uvs.end(), {t[2 * i], 1.0 - t[2 * i + 1]});
            }
        }
    ISEAM_CHECK(!m.corners.empty(), ISEAM_STATUS_INVALID_MESH, "%s: no triangles", path.c_str());
    ISEAM_CHECK(!(any_uv && any_without_uv), ISEAM_STATUS_INVALID_MESH,
                "%s: some primitives have TEXCOORD_0 and some do not", path.c_str());
    m.set_facet_sizes(vector<uint32_t>(m.corners.size() / 3, 3));
    m.uvs.assign(uvs.begin(), uvs.end());
    return m;
}

void write_gltf(const string& path_in, const Mesh& mesh, iseam_filter filter, const string& texture_in) {
    const std::string path(path_in.c_str()), texture_path(texture_in.c_str());  // tinygltf speaks std::string
    ISEAM_CHECK(mesh.has_uvs(), ISEAM_STATUS_INVALID_ARGUMENT, "%s: glTF export needs a mesh with UVs", path.c_str());
    const bool binary = ends_with(path, ".glb");
    ISEAM_CHECK(binary || ends_with(path, ".gltf"), ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: a glTF file ends in .glb or .gltf", path.c_str());
    struct stat st;
    ISEAM_CHECK(::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode), ISEAM_STATUS_IO_ERROR,
                "%s: exists and is not a regular file; not replacing it", path.c_str());
    // glTF vertices: one per distinct (vertex, UV) among the corners.
    std::map<std::tuple<uint32_t, float, float>, uint32_t> vertex_of;
    std::vector<float> positions, uvs;
    std::vector<uint32_t> corner_vertex(mesh.corner_count());
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t c = 0; c < mesh.corner_count(); ++c) {
        const float u = float(mesh.uvs[2 * c]), v = float(1.0 - mesh.uvs[2 * c + 1]);
        const auto key = std::make_tuple(mesh.corners[c], u, v);
        const auto it = vertex_of.find(key);
        if (it != vertex_of.end()) {
            corner_vertex[c] = it->second;
            continue;
        }
        corner_vertex[c] = uint32_t(uvs.size() / 2);
        vertex_of.emplace(key, corner_vertex[c]);
        for (int d = 0; d < 3; ++d) {
            const float x = float(mesh.positions[3 * size_t(mesh.corners[c]) + d]);
            positions.push_back(x);
            lo[d] = std::min(lo[d], x), hi[d] = std::max(hi[d], x);
        }
        uvs.insert(uvs.end(), {u, v});
    }
    std::vector<uint32_t> indices;
    for (size_t f = 0; f < mesh.facet_count(); ++f)
        for (uint32_t k = mesh.facet_offsets[f] + 1; k + 1 < mesh.facet_offsets[f + 1]; ++k)
            indices.insert(indices.end(), {corner_vertex[mesh.facet_offsets[f]], corner_vertex[k], corner_vertex[k + 1]});

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = std::string("iseam ") + iseam_version_string();
    tinygltf::Buffer buffer;
    auto add_view = [&](const void* data, size_t bytes, int target) {
        while (buffer.data.size() % 4) buffer.data.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.data.size();
        view.byteLength = bytes;
        view.target = target;
        const unsigned char* p = static_cast<const unsigned char*>(data);
        buffer.data.insert(buffer.data.end(), p, p + bytes);
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    };
    auto add_accessor = [&](int view, int component, size_t count, int type) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.componentType = component;
        a.count = count;
        a.type = type;
        model.accessors.push_back(a);
        return int(model.accessors.size() - 1);
    };
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] =
        add_accessor(add_view(positions.data(), positions.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                     TINYGLTF_COMPONENT_TYPE_FLOAT, positions.size() / 3, TINYGLTF_TYPE_VEC3);
    model.accessors.back().minValues = {lo[0], lo[1], lo[2]};
    model.accessors.back().maxValues = {hi[0], hi[1], hi[2]};
    prim.attributes["TEXCOORD_0"] = add_accessor(add_view(uvs.data(), uvs.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                                                 TINYGLTF_COMPONENT_TYPE_FLOAT, uvs.size() / 2, TINYGLTF_TYPE_VEC2);
    prim.indices = add_accessor(add_view(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, indices.size(), TINYGLTF_TYPE_SCALAR);
    if (!texture_path.empty()) {
        const bool png = ends_with(texture_path, ".png");
        ISEAM_CHECK(png || ends_with(texture_path, ".jpg") || ends_with(texture_path, ".jpeg"),
                    ISEAM_STATUS_INVALID_ARGUMENT, "%s: glTF embeds PNG or JPEG textures only", texture_path.c_str());
        std::ifstream in(texture_path, std::ios::binary);
        ISEAM_CHECK(in.good(), ISEAM_STATUS_IO_ERROR, "%s: cannot open: %s", texture_path.c_str(), std::strerror(errno));
        const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        tinygltf::Image image;
        image.bufferView = add_view(bytes.data(), bytes.size(), 0);
        model.bufferViews.back().target = 0;
        image.mimeType = png ? "image/png" : "image/jpeg";
        model.images.push_back(image);
        tinygltf::Sampler sampler;
        const bool nearest = filter == ISEAM_FILTER_NEAREST;
        sampler.magFilter = sampler.minFilter = nearest ? TINYGLTF_TEXTURE_FILTER_NEAREST : TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        tinygltf::Value::Object extras;
        extras["iseam_filter"] = tinygltf::Value(std::string(iseam_filter_name(filter)));
        if (filter == ISEAM_FILTER_BIQUADRATIC || filter == ISEAM_FILTER_BICUBIC)
            extras["iseam_note"] = tinygltf::Value(std::string(
                "seamless only when sampled with iseam's B-spline shader (examples/glsl); hardware LINEAR is not"));
        sampler.extras = tinygltf::Value(extras);
        model.samplers.push_back(sampler);
        tinygltf::Texture texture;
        texture.sampler = 0;
        texture.source = 0;
        model.textures.push_back(texture);
        tinygltf::Material material;
        material.pbrMetallicRoughness.baseColorTexture.index = 0;
        material.pbrMetallicRoughness.metallicFactor = 0;
        material.pbrMetallicRoughness.roughnessFactor = 1;
        model.materials.push_back(material);
        prim.material = 0;
    }
    model.buffers.push_back(buffer);
    tinygltf::Mesh m;
    m.primitives.push_back(prim);
    model.meshes.push_back(m);
    tinygltf::Node node;
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    AtomicFile file(path_in);
    tinygltf::TinyGLTF writer;
    ISEAM_CHECK(writer.WriteGltfSceneToFile(&model, std::string(file.temporary().c_str()), true, true, !binary, binary),
                ISEAM_STATUS_IO_ERROR, "%s: cannot write: the glTF writer failed", path.c_str());
    file.commit();
}

}  // namespace iseam::io
